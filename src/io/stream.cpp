// Chunked table reading and writing (phm/io/stream.hpp).
#include <phm/io.hpp>
#include <phm/io/stream.hpp>

#include "column_names.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cstring>
#include <span>
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

namespace phm::io {

namespace {

/// A file opened for reading, closed on scope exit. @throws phm::runtime_error with the OS reason.
struct InputFile {
  std::FILE* f = nullptr;
  explicit InputFile(const std::filesystem::path& path) {
    if (auto* outputs = OutputSet::current()) outputs->note_input(path);  // outputs may not alias inputs
    f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) detail::raise<runtime_error>("cannot read '", path.string(), "': ", std::strerror(errno));
  }
  ~InputFile() {
    if (f != nullptr) std::fclose(f);
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  /// Append up to `n` bytes to `out`; the count read (0 at the end).
  std::size_t append(std::string& out, std::size_t n, const std::string& source) {
    const std::size_t old = out.size();
    out.resize(old + n);
    const std::size_t got = std::fread(out.data() + old, 1, n, f);
    out.resize(old + got);
    if (got < n && std::ferror(f)) detail::raise<runtime_error>("cannot read '", source, "': ", std::strerror(errno));
    return got;
  }
  /// Fill `out` with exactly out.size() bytes. @throws phm::invalid_argument if the file ends first.
  void read_exact(std::string& out, const std::string& source) {
    const std::size_t got = out.empty() ? 0 : std::fread(out.data(), 1, out.size(), f);
    if (got < out.size() && std::ferror(f)) detail::raise<runtime_error>("cannot read '", source, "': ", std::strerror(errno));
    if (got < out.size())
      detail::raise<invalid_argument>(source, ": .npy data is truncated (the file shrank while it was read)");
  }
};

/// `h` with field `f` only (still named, so decoded as a structured field of h's records).
NpyHeader single_field(const NpyHeader& h, const NpyField& f) {
  NpyHeader one;
  one.shape = h.shape;
  one.fortran = h.fortran;
  one.data_offset = h.data_offset;
  one.itemsize = h.itemsize;
  one.fields.push_back(f);
  return one;
}

/// A little-endian float64 item on a little-endian host: its bytes are the double.
bool native_f8(const NpyField& f) {
  return f.kind == 'f' && f.size == 8 && !f.big_endian && std::endian::native == std::endian::little;
}

/// Copy the float64 at byte `offsets[j]` of each of `n` records of `stride` bytes into `out[j][k]`.
/// The records are walked in blocks that stay in the L2 cache and every field is taken from the
/// block before the next one is read, so the input is streamed from memory once whatever the number
/// of fields (one field at a time over the whole input would stream it once per field: a record of
/// 8 fields is one cache line, so each pass reads every line).
void gather_f8(const unsigned char* data, std::size_t n, std::size_t stride, const std::vector<std::size_t>& offsets,
               const std::vector<double*>& out) {
  constexpr std::size_t block = 2048;
  for (std::size_t begin = 0; begin < n; begin += block) {
    const std::size_t end = std::min(n, begin + block);
    for (std::size_t j = 0; j < offsets.size(); ++j) {
      const unsigned char* in = data + offsets[j];
      double* o = out[j];
      for (std::size_t k = begin; k < end; ++k) std::memcpy(o + k, in + k * stride, 8);
    }
  }
}

/// `n` records along the first axis of a .npy array starting at `data`, as a table (the columns of
/// table_from_npy()). Structured '<f8' fields and plain 2-D '<f8' columns are gathered in one pass
/// (gather_f8); other items are decoded by decode_npy_records().
Table records_table(const NpyHeader& h, const unsigned char* data, std::size_t n, const std::string& name,
                    std::string_view source) {
  const bool structured = !h.fields.front().name.empty();
  const bool plain_2d = !structured && h.shape.size() == 2 && !h.fortran && native_f8(h.fields.front());
  if (!(structured && h.shape.size() == 1) && !plain_2d)
    return table_from_npy(decode_npy_records(h, data, n, source), h.shape.size() == 1 ? name : "", source);
  const std::size_t cols = plain_2d ? h.shape[1] : h.fields.size();
  if (plain_2d) detail::check_npy_width(cols, source);
  std::vector<std::vector<double>> columns(cols);
  std::vector<std::size_t> offsets;
  std::vector<double*> targets;
  for (std::size_t j = 0; j < cols; ++j) {
    if (!plain_2d && !native_f8(h.fields[j])) continue;  // decoded below
    columns[j].resize(n);
    offsets.push_back(plain_2d ? 8 * j : h.fields[j].offset);
    targets.push_back(columns[j].data());
  }
  gather_f8(data, n, plain_2d ? 8 * cols : h.itemsize, offsets, targets);
  Table t;
  for (std::size_t j = 0; j < cols; ++j) {
    if (plain_2d) {
      t.add_numeric_column(name.empty() ? std::to_string(j + 1) : name + ":" + std::to_string(j + 1), std::move(columns[j]));
      continue;
    }
    const NpyField& f = h.fields[j];
    if (native_f8(f)) {
      t.add_numeric_column(f.name, std::move(columns[j]));
    } else if (f.kind == 'U') {
      t.add_column(f.name, std::move(decode_npy_records(single_field(h, f), data, n, source).text[0]));
    } else {
      t.add_numeric_column(f.name, std::move(decode_npy_records(single_field(h, f), data, n, source).values));
    }
  }
  return t;
}

constexpr std::size_t read_block = std::size_t{1} << 20;

/// Position just past the `records`-th record end ('\n' outside quotes) of text[from..), or npos.
/// `count` and `in_quotes` carry the scan state between calls on a growing text.
std::size_t record_boundary(const std::string& text, std::size_t& from, std::size_t& count, bool& in_quotes,
                            std::size_t records, bool has_quotes) {
  const char* p = text.data();
  const std::size_t n = text.size();
  while (from < n) {
    if (!has_quotes) {
      const void* nl = std::memchr(p + from, '\n', n - from);
      if (nl == nullptr) {
        from = n;
        return std::string::npos;
      }
      from = static_cast<std::size_t>(static_cast<const char*>(nl) - p) + 1;
      if (++count == records) return from;
      continue;
    }
    const char c = p[from++];
    if (c == '"') in_quotes = !in_quotes;
    else if (c == '\n' && !in_quotes && ++count == records) return from;
  }
  return std::string::npos;
}

}  // namespace

struct ChunkReader::Impl {
  enum class Kind { csv, npy, whole };
  Kind kind = Kind::whole;
  std::string source;
  std::size_t chunk_rows;
  std::size_t rows_read = 0;
  std::optional<double> rate;
  std::unique_ptr<InputFile> file;
  // csv
  std::string header;       // the header record, without its line end
  std::size_t header_lines = 1;
  std::size_t next_line = 2;  // file line number of carry[0]
  std::string carry;
  bool eof = false;
  bool has_quotes = false;
  std::size_t last_block = 0;  // bytes of the previous block (the next text's reserve)
  // The texts of the last two chunks. The caller holds the newest chunk while asking for the next;
  // the older text is reused (its pages already touched) once no table refers to it any more.
  std::array<std::shared_ptr<std::string>, 2> texts;
  std::size_t text_slot = 0;
  // npy
  NpyHeader npy;
  std::string npy_name;
  std::size_t npy_rows = 0, row_bytes = 0;
  std::string buffer;
  // whole
  Table whole;

  Impl(const std::filesystem::path& path, const ReadOptions& o, std::size_t rows) : source(path.string()), chunk_rows(rows) {
    PHM_CHECK(rows > 0, "phm::io::ChunkReader", "chunk_rows must be > 0");
    const Format f = format_of(path, o.format);
    if (f == Format::csv && open_csv(path, o)) return;
    if (f == Format::npy && open_npy(path, o)) return;
    file.reset();
    Recording r = read_recording(path, o);
    whole = std::move(r.table);
    rate = r.sample_rate;
    kind = Kind::whole;
  }

  bool open_csv(const std::filesystem::path& path, const ReadOptions& o) {
    const bool defaults = o.text.header == DelimitedOptions::Header::automatic && o.text.comment == '\0' &&
                          (o.text.delimiter == '\0' || o.text.delimiter == ',');
    if (!defaults) return false;
    file = std::make_unique<InputFile>(path);
    while (!eof && carry.find('\n') == std::string::npos) eof = file->append(carry, read_block, source) == 0;
    if (carry.size() >= 3 && carry.compare(0, 3, "\xEF\xBB\xBF") == 0) carry.erase(0, 3);
    if (carry.empty()) return false;
    const detail::DelimitedLayout layout = detail::detect_layout(carry, o.text, source);
    if (layout.delimiter != ',' || !layout.had_header) return false;
    has_quotes = true;  // the header may be quoted: find its end with the quote-aware scan
    std::size_t from = 0, count = 0;
    bool quoted = false;
    std::size_t end = record_boundary(carry, from, count, quoted, 1, true);
    while (end == std::string::npos && !eof) {
      eof = file->append(carry, read_block, source) == 0;
      end = record_boundary(carry, from, count, quoted, 1, true);
    }
    if (end == std::string::npos) end = carry.size();
    header.assign(carry, 0, end);
    header_lines = static_cast<std::size_t>(std::count(header.begin(), header.end(), '\n'));
    if (!header.empty() && header.back() == '\n') header.pop_back();
    else ++header_lines;
    carry.erase(0, end);
    has_quotes = carry.find('"') != std::string::npos;  // the data so far; next_csv() watches what follows
    next_line = 1 + header_lines;
    (void)parse_csv(header + "\n", source);  // header errors (empty, duplicate names) now
    kind = Kind::csv;
    return true;
  }

  bool open_npy(const std::filesystem::path& path, const ReadOptions& o) {
    file = std::make_unique<InputFile>(path);
    std::string head;
    file->append(head, 12, source);
    std::size_t length = 0;
    if (head.size() >= 10 && (head[6] == 1)) length = 10 + (static_cast<unsigned char>(head[8]) | (std::size_t{static_cast<unsigned char>(head[9])} << 8));
    else if (head.size() >= 12 && (head[6] == 2 || head[6] == 3))
      length = 12 + (std::size_t{static_cast<unsigned char>(head[8])} | (std::size_t{static_cast<unsigned char>(head[9])} << 8) |
                     (std::size_t{static_cast<unsigned char>(head[10])} << 16) |
                     (std::size_t{static_cast<unsigned char>(head[11])} << 24));
    else return false;  // not a .npy: the whole-file reader gives the message
    if (length > head.size()) file->append(head, length - head.size(), source);
    npy = parse_npy_header(head, source);
    const bool structured = !npy.fields.front().name.empty();
    if (npy.shape.empty() || npy.shape.size() > 2 || (npy.fortran && npy.shape.size() > 1) ||
        (structured && npy.shape.size() != 1) || (!structured && npy.fields.front().kind == 'U'))
      return false;
    npy_rows = npy.shape[0];
    row_bytes = npy.itemsize * (npy.shape.size() == 2 ? npy.shape[1] : 1);
    struct stat st {};
    if (::fstat(::fileno(file->f), &st) != 0 || !S_ISREG(st.st_mode)) return false;
    const auto size = static_cast<std::size_t>(st.st_size);
    if (row_bytes != 0 && npy_rows > (std::numeric_limits<std::size_t>::max() - npy.data_offset) / row_bytes) return false;
    if (size != npy.data_offset + npy_rows * row_bytes) return false;  // truncated or long: parse_npy words it
    if (std::fseek(file->f, static_cast<long>(npy.data_offset), SEEK_SET) != 0) return false;
    npy_name = npy.shape.size() == 1 && !o.variables.empty() ? o.variables.front() : "";
    kind = Kind::npy;
    return true;
  }

  /// The next block of records, read straight after a copy of the header into the text the chunk
  /// keeps (only the partial record past the block is copied on, to the next text).
  bool next_csv(Table& chunk) {
    while (true) {
      text_slot ^= 1;
      std::shared_ptr<std::string>& slot = texts[text_slot];
      if (slot == nullptr || slot.use_count() > 1) slot = std::make_shared<std::string>();
      std::shared_ptr<std::string> text = slot;
      text->clear();
      text->reserve(header.size() + 1 + std::max(last_block, carry.size()) + 2 * read_block);
      text->append(header).append("\n").append(carry);
      const std::size_t carry_size = carry.size();
      carry.clear();
      const std::size_t base = header.size() + 1;
      std::size_t from = base, count = 0;
      bool quoted = false;
      std::size_t end = record_boundary(*text, from, count, quoted, chunk_rows, has_quotes);
      // Read about the previous chunk's size (plus a margin), then in read_block steps: the bytes
      // past the chunk's last record are copied on to the next text, so an over-read costs twice.
      std::size_t want = last_block > carry_size ? last_block - carry_size + read_block / 16 : read_block;
      while (end == std::string::npos && !eof) {
        const std::size_t old = text->size();
        eof = file->append(*text, want, source) == 0;
        want = last_block == 0 ? std::max(read_block, text->size() - base) : read_block;
        if (!has_quotes && std::memchr(text->data() + old, '"', text->size() - old) != nullptr) {
          has_quotes = true;  // rescan this chunk quote-aware
          from = base;
          count = 0;
          quoted = false;
        }
        end = record_boundary(*text, from, count, quoted, chunk_rows, has_quotes);
      }
      if (end == std::string::npos) end = text->size();
      if (end == base) return false;
      carry.assign(*text, end, std::string::npos);
      text->resize(end);
      last_block = end - base;
      const std::size_t first_line = next_line - header_lines;
      // Without quotes every line end counted by record_boundary is a record end.
      next_line += has_quotes ? static_cast<std::size_t>(std::count(text->begin() + static_cast<std::ptrdiff_t>(base),
                                                                     text->end(), '\n'))
                              : count;
      chunk = parse_csv_owned(std::move(text), source, first_line);
      if (chunk.rows() > 0) return true;  // else only blank lines: read on
    }
  }

  bool next_npy(Table& chunk) {
    const std::size_t n = std::min(chunk_rows, npy_rows - rows_read);
    if (n == 0) return false;
    buffer.resize(n * row_bytes);  // the same size chunk after chunk: no refill, no new pages
    file->read_exact(buffer, source);
    chunk = records_table(npy, reinterpret_cast<const unsigned char*>(buffer.data()), n, npy_name, source);
    return true;
  }
};

ChunkReader::ChunkReader(const std::filesystem::path& path, const ReadOptions& options, std::size_t chunk_rows)
    : impl_(std::make_unique<Impl>(path, options, chunk_rows)) {}
ChunkReader::~ChunkReader() = default;

bool ChunkReader::next(Table& chunk) {
  Impl& m = *impl_;
  bool got = false;
  switch (m.kind) {
    case Impl::Kind::csv: got = m.next_csv(chunk); break;
    case Impl::Kind::npy: got = m.next_npy(chunk); break;
    case Impl::Kind::whole:
      if (m.rows_read < m.whole.rows()) {
        const std::size_t end = std::min(m.whole.rows(), m.rows_read + m.chunk_rows);
        chunk = m.rows_read == 0 && end == m.whole.rows() ? m.whole : slice_rows(m.whole, m.rows_read, end);
        got = true;
      }
      break;
  }
  if (got) m.rows_read += chunk.rows();
  return got;
}

bool ChunkReader::streamed() const noexcept { return impl_->kind != Impl::Kind::whole; }
const std::optional<double>& ChunkReader::sample_rate() const noexcept { return impl_->rate; }
std::size_t ChunkReader::rows_read() const noexcept { return impl_->rows_read; }

Table slice_rows(const Table& table, std::size_t begin, std::size_t end) {
  PHM_CHECK(begin <= end && end <= table.rows(), "phm::io::slice_rows", "rows [", begin, ", ", end, ") of ",
            table.rows());
  Table out;
  for (std::size_t j = 0; j < table.cols(); ++j) {
    const std::string& name = table.names()[j];
    if (table.is_numeric(j)) {
      const Vector v = table.column(name);
      out.add_column(name, v.segment(static_cast<Index>(begin), static_cast<Index>(end - begin)));
    } else {
      const auto cells = table.text(name);
      out.add_column(name, std::vector<std::string>(cells.begin() + static_cast<std::ptrdiff_t>(begin),
                                                    cells.begin() + static_cast<std::ptrdiff_t>(end)));
    }
  }
  return out;
}

ChunkWriter::ChunkWriter(OutputStream& out, Format format) : out_(out), format_(format) {
  PHM_CHECK(format == Format::csv || format == Format::npy, "phm::io::ChunkWriter",
            "tables are written as .csv or .npy, not ", to_string(format));
}

void ChunkWriter::start(const Table& chunk) {
  names_ = chunk.names();
  started_ = true;
  if (format_ == Format::csv) {
    Table empty;
    for (const auto& n : names_) empty.add_column(n, Vector());
    const std::string h = format_csv(empty);
    header_size_ = h.size();
    out_.write(h);
  } else {
    const std::string h = format_npy_f8_header(names_, 0);
    header_size_ = h.size();
    out_.write(h);
  }
}

void ChunkWriter::write(const Table& chunk) {
  if (!started_) start(chunk);
  PHM_CHECK(chunk.names() == names_, "phm::io::ChunkWriter::write", "a chunk has other columns than the first");
  rows_ += chunk.rows();
  if (format_ == Format::csv) {
    const std::string text = format_csv(chunk);
    out_.write(std::string_view(text).substr(header_size_));  // the same header as start() wrote
    return;
  }
  static_assert(std::endian::native == std::endian::little, "the .npy writer assumes a little-endian host");
  const std::size_t cols = names_.size(), rows = chunk.rows();
  std::vector<std::span<const double>> columns(cols);
  for (std::size_t j = 0; j < cols; ++j) {
    PHM_CHECK(chunk.is_numeric(j), "phm::io::ChunkWriter::write", "column '", names_[j],
              "' holds text, which a streamed .npy cannot (write .csv)");
    columns[j] = chunk.values(j);
  }
  buffer_.resize(rows * cols * 8);
  char* p = buffer_.data();
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j, p += 8) std::memcpy(p, columns[j].data() + i, 8);
  out_.write(buffer_);
}

void ChunkWriter::finish(const std::vector<std::string>& names_if_empty) {
  if (!started_) {
    Table empty;
    for (const auto& n : names_if_empty) empty.add_column(n, Vector());
    start(empty);
  }
  if (format_ == Format::npy) out_.overwrite(0, format_npy_f8_header(names_, rows_, header_size_));
}

Table read_npy_table(const std::filesystem::path& path, const std::string& name) {
  if (auto* outputs = OutputSet::current()) outputs->note_input(path);
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  struct stat st {};
  if (fd < 0 || ::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size == 0) {
    if (fd >= 0) ::close(fd);
    const NpyArray a = read_npy(path);  // words the error (missing, folder, empty)
    return table_from_npy(a, a.shape.size() == 1 ? name : "", path.string());
  }
  const auto size = static_cast<std::size_t>(st.st_size);
  void* map = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
  ::close(fd);
  if (map == MAP_FAILED) {
    const NpyArray a = read_npy(path);
    return table_from_npy(a, a.shape.size() == 1 ? name : "", path.string());
  }
  struct Unmap {
    void* p;
    std::size_t n;
    ~Unmap() { ::munmap(p, n); }
  } unmap{map, size};
  const std::string_view bytes(static_cast<const char*>(map), size);
  const NpyHeader h = parse_npy_header(bytes, path.string());
  const bool structured = !h.fields.front().name.empty();
  const bool gathered = (structured && h.shape.size() == 1) ||
                        (!structured && h.shape.size() == 2 && !h.fortran && native_f8(h.fields.front()));
  const std::size_t row_bytes = h.itemsize * (h.shape.size() == 2 ? h.shape[1] : 1);
  const bool exact = gathered && h.data_offset <= size && (row_bytes == 0 || h.shape[0] <= (size - h.data_offset) / row_bytes) &&
                     size == h.data_offset + h.shape[0] * row_bytes;
  if (!exact) {
    const NpyArray a = parse_npy(bytes, path.string());  // plain arrays, and the size errors
    return table_from_npy(a, a.shape.size() == 1 ? name : "", path.string());
  }
  return records_table(h, reinterpret_cast<const unsigned char*>(bytes.data()) + h.data_offset, h.shape[0], name,
                       path.string());
}

}  // namespace phm::io
