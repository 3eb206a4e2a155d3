// Implementation of phm::io (CSV tables, atomic writes, JSON files).
#include <phm/io.hpp>

#include "column_names.hpp"
#include "decimal.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <system_error>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace phm::io {

namespace {

// Splits one CSV record starting at `pos`; handles RFC 4180 quoting. Returns false at end of input.
bool next_record(std::string_view text, std::size_t& pos, std::vector<std::string>& fields, std::size_t& line,
                 std::string_view source) {
  fields.clear();
  if (pos >= text.size()) return false;
  std::string field;
  bool quoted = false;
  const std::size_t start_line = line;
  while (pos < text.size()) {
    const char c = text[pos];
    if (quoted) {
      if (c == '"') {
        if (pos + 1 < text.size() && text[pos + 1] == '"') {
          field.push_back('"');
          pos += 2;
          continue;
        }
        quoted = false;
        ++pos;
        continue;
      }
      if (c == '\n') ++line;
      field.push_back(c);
      ++pos;
      continue;
    }
    if (c == '"') {
      quoted = true;
      ++pos;
    } else if (c == ',') {
      fields.push_back(std::move(field));
      field.clear();
      ++pos;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && pos + 1 < text.size() && text[pos + 1] == '\n') ++pos;
      ++pos;
      ++line;
      fields.push_back(std::move(field));
      return true;
    } else {
      field.push_back(c);
      ++pos;
    }
  }
  if (quoted) detail::raise<invalid_argument>(source, ": unterminated quoted field starting on line ", start_line);
  fields.push_back(std::move(field));
  ++line;
  return true;
}

std::vector<std::string> source_cells(std::string_view text, std::size_t offset, std::size_t line, std::size_t field,
                                      std::size_t rows, std::string_view source);

bool needs_quotes(std::string_view cell) {
  return cell.find_first_of(",\"\n\r") != std::string_view::npos;
}

void append_cell(std::string& out, std::string_view cell) {
  if (!needs_quotes(cell)) {
    out.append(cell);
    return;
  }
  out.push_back('"');
  for (const char c : cell) {
    if (c == '"') out.push_back('"');
    out.push_back(c);
  }
  out.push_back('"');
}

}  // namespace

std::string format_number(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

bool Table::has(std::string_view name) const noexcept { return positions_.find(name) != positions_.end(); }

std::size_t Table::index(std::string_view name) const {
  const auto it = positions_.find(name);
  if (it == positions_.end()) {
    std::string available;
    for (const auto& n : names_) available += (available.empty() ? "" : ", ") + n;
    detail::raise<invalid_argument>("phm::io::Table: no column named '", name, "' (columns: ", available, ")");
  }
  return it->second;
}

void Table::append_name(std::string name) {
  positions_.emplace(name, names_.size());
  names_.push_back(std::move(name));
}

bool Table::is_numeric(std::size_t column) const {
  PHM_CHECK(column < columns_.size(), "phm::io::Table::is_numeric", "column ", column, " out of range (",
            columns_.size(), " columns)");
  return columns_[column].numeric;
}

const Table::Column& Table::get(std::string_view name) const { return columns_[index(name)]; }

Vector Table::column(std::string_view name) const {
  const Column& c = get(name);
  PHM_CHECK(c.numeric, "phm::io::Table::column", "column '", name, "' is not numeric (", c.first_text.empty() ? std::string("text cells") : c.first_text, ")");
  return Eigen::Map<const Vector>(c.values.data(), static_cast<Index>(c.values.size()));
}

std::span<const double> Table::values(std::size_t column) const {
  PHM_CHECK(column < columns_.size(), "phm::io::Table::values", "column ", column, " of ", columns_.size());
  const Column& c = columns_[column];
  PHM_CHECK(c.numeric, "phm::io::Table::values", "column '", names_[column], "' is not numeric");
  return c.values;
}

std::vector<std::string> Table::text(std::string_view name) const {
  const Column& c = get(name);
  if (!c.numeric) return c.cells;
  if (source_text_ && c.source_field != npos) {
    const std::string_view all(*source_text_);
    return source_cells(all.substr(data_offset_), 0, data_line_, c.source_field, rows_, "<csv>");
  }
  std::vector<std::string> out;
  out.reserve(c.values.size());
  for (const double v : c.values) out.push_back(format_number(v));
  return out;
}

Matrix Table::matrix(const std::vector<std::string>& names) const {
  Matrix m(static_cast<Index>(rows_), static_cast<Index>(names.size()));
  for (std::size_t j = 0; j < names.size(); ++j) {  // straight from the column's storage: one copy
    const std::size_t at = index(names[j]);
    if (!columns_[at].numeric) (void)column(names[j]);  // throws, saying where the text begins
    const std::vector<double>& v = columns_[at].values;
    m.col(static_cast<Index>(j)) = Eigen::Map<const Vector>(v.data(), static_cast<Index>(v.size()));
  }
  return m;
}

std::vector<std::string> Table::numeric_names(const std::vector<std::string>& exclude) const {
  std::vector<std::string> out;
  for (std::size_t j = 0; j < names_.size(); ++j)
    if (columns_[j].numeric && std::find(exclude.begin(), exclude.end(), names_[j]) == exclude.end())
      out.push_back(names_[j]);
  return out;
}

void Table::check_new_column(const std::string& name, std::size_t length) const {
  PHM_CHECK(!name.empty(), "phm::io::Table::add_column", "column name must not be empty");
  PHM_CHECK(!has(name), "phm::io::Table::add_column", "duplicate column name '", name, "'");
  PHM_CHECK(names_.empty() || length == rows_, "phm::io::Table::add_column", "column '", name, "' has ", length,
            " rows but the table has ", rows_);
}

void Table::add_column(std::string name, const Eigen::Ref<const Vector>& values) {
  check_new_column(name, static_cast<std::size_t>(values.size()));
  Column c;
  c.values.assign(values.data(), values.data() + values.size());
  rows_ = c.values.size();
  append_name(std::move(name));
  columns_.push_back(std::move(c));
}

void Table::add_numeric_column(std::string name, std::vector<double>&& values) {
  check_new_column(name, values.size());
  Column c;
  c.values = std::move(values);
  rows_ = c.values.size();
  append_name(std::move(name));
  columns_.push_back(std::move(c));
}

void Table::add_column(std::string name, std::vector<std::string> cells) {
  check_new_column(name, cells.size());
  Column c;
  c.numeric = false;
  c.cells = std::move(cells);
  rows_ = c.cells.size();
  append_name(std::move(name));
  columns_.push_back(std::move(c));
}

void Table::reserve_columns(std::size_t columns) {
  names_.reserve(columns);
  columns_.reserve(columns);
  positions_.reserve(columns);
}

void Table::add_columns(const std::vector<std::string>& names, const Eigen::Ref<const Matrix>& values) {
  PHM_CHECK(static_cast<Index>(names.size()) == values.cols(), "phm::io::Table::add_columns", names.size(),
            " names for ", values.cols(), " columns");
  reserve_columns(cols() + names.size());
  for (std::size_t j = 0; j < names.size(); ++j) add_column(names[j], values.col(static_cast<Index>(j)));
}

namespace {

// One record of the data part: fields as views. Lines without a quote are split in place
// (the fast path); a line with a quote goes through next_record (RFC 4180, may span lines).
class RecordReader {
 public:
  RecordReader(std::string_view text, std::size_t offset, std::size_t line, std::string_view source)
      : text_(text), pos_(offset), line_(line), source_(source) {}

  /// Where the next record starts, and a move past `lines` lines read elsewhere (the fast path).
  [[nodiscard]] std::size_t position() const noexcept { return pos_; }
  void skip_to(std::size_t pos, std::size_t lines) noexcept { pos_ = pos, line_ += lines; }

  /// Next non-blank record; false at the end. `record_line` is its first line.
  bool next(std::vector<std::string_view>& fields, std::size_t& record_line) {
    while (pos_ < text_.size()) {
      record_line = line_;
      const char* base = text_.data();
      const std::size_t rest = text_.size() - pos_;
      const void* nl = std::memchr(base + pos_, '\n', rest);
      const std::size_t end = nl ? static_cast<std::size_t>(static_cast<const char*>(nl) - base) : text_.size();
      std::size_t content_end = end;
      if (content_end > pos_ && base[content_end - 1] == '\r') --content_end;
      const std::string_view content = text_.substr(pos_, content_end - pos_);
      fields.clear();
      if (content.find('"') != std::string_view::npos) {
        std::size_t line = line_;
        next_record(text_, pos_, owned_, line, source_);
        line_ = line;
        for (const auto& f : owned_) fields.emplace_back(f);
        return true;
      }
      pos_ = nl ? end + 1 : text_.size();
      ++line_;
      if (content.empty()) continue;  // blank line
      std::size_t start = 0;
      while (true) {
        const std::size_t comma = content.find(',', start);
        if (comma == std::string_view::npos) {
          fields.push_back(content.substr(start));
          break;
        }
        fields.push_back(content.substr(start, comma - start));
        start = comma + 1;
      }
      return true;
    }
    return false;
  }

 private:
  std::string_view text_;
  std::size_t pos_;
  std::size_t line_;
  std::string_view source_;
  std::vector<std::string> owned_;
};

// The fast path of a data line: `n` plain decimal numbers (a digit or '.' first, after at most one
// '-') read in place (detail::read_decimal), separated by commas, ending at "\n", "\r\n" or the text's end.
// The values go to `row`; the result is where the next line starts, or nullptr for anything else (a
// quote, text, a blank, an empty cell, a number out of the double's range, too few or too many
// fields, a blank line), which the general path then reads from the line's start: the fast path
// accepts only what the general one would read to the same bits (both correctly rounded).
// One pass over the bytes instead of splitting into fields first: 1.8x -> >5x numpy.loadtxt.
const char* numeric_row(const char* p, const char* const end, std::size_t n, double* row) noexcept {
  for (std::size_t j = 0; j < n; ++j) {
    p = detail::read_decimal(p, end, row[j]);
    if (p == nullptr) return nullptr;
    if (j + 1 < n) {
      if (p == end || *p != ',') return nullptr;
      ++p;
    }
  }
  if (p == end) return p;
  if (*p == '\r') ++p;
  if (p == end) return p;
  return *p == '\n' ? p + 1 : nullptr;
}

// A numeric cell: the in-place fast path of from_chars, else the full grammar.
NumberStatus read_number(std::string_view cell, double& out) noexcept {
  if (!cell.empty()) {
    const char c = cell.front();
    if ((c >= '0' && c <= '9') || c == '-' || c == '.') {
      const auto r = std::from_chars(cell.data(), cell.data() + cell.size(), out);
      if (r.ec == std::errc() && r.ptr == cell.data() + cell.size()) return NumberStatus::ok;
    }
  }
  return parse_number(cell, out);
}

// The original text of field `field` in the first `rows` records from `offset`.
std::vector<std::string> source_cells(std::string_view text, std::size_t offset, std::size_t line, std::size_t field,
                                      std::size_t rows, std::string_view source) {
  std::vector<std::string> cells;
  cells.reserve(rows);
  RecordReader reader(text, offset, line, source);
  std::vector<std::string_view> fields;
  std::size_t record_line = 0;
  while (cells.size() < rows && reader.next(fields, record_line)) {
    if (fields.size() == 1 && fields[0].empty()) continue;
    cells.emplace_back(fields[field]);
  }
  return cells;
}

std::vector<std::string> read_header(std::string_view text, std::size_t& pos, std::size_t& line, std::string_view source) {
  std::vector<std::string> header;
  const std::size_t bad = detail::invalid_utf8_offset(text.substr(0, std::min(text.find('\n'), text.size())));
  if (!next_record(text, pos, header, line, source) || (header.size() == 1 && header[0].empty()))
    detail::raise<invalid_argument>(source, ": empty CSV input (a header row is required)");
  if (bad != std::string_view::npos && bad < pos)
    detail::raise<invalid_argument>(source, ": the header row is not valid UTF-8 (byte ", static_cast<unsigned>(
                                        static_cast<unsigned char>(text[bad])), " at byte offset ", bad,
                                    " of the text after any BOM; re-save the file as UTF-8)");
  for (std::size_t j = 0; j < header.size(); ++j)
    if (header[j].empty()) detail::raise<invalid_argument>(source, ": header column ", j + 1, " has no name");
  if (const auto dup = detail::first_duplicate(header))
    detail::raise<invalid_argument>(source, ": duplicate column name '", header[dup->second], "'");
  return header;
}

}  // namespace

Table parse_csv_owned(std::shared_ptr<const std::string> owned, std::string_view source, std::size_t first_line) {
  PHM_CHECK(owned != nullptr, "phm::io::parse_csv_owned", "text must not be null");
  const std::string_view all(*owned);
  const std::string_view text = detail::strip_bom(all);
  const std::size_t bom = all.size() - text.size();
  std::size_t pos = 0, line = first_line;
  const std::vector<std::string> header = read_header(text, pos, line, source);
  const std::size_t n_cols = header.size();
  const std::size_t data_offset = pos, data_line = line;

  std::vector<Table::Column> columns(n_cols);
  std::vector<std::string> overflow(n_cols);  // first out-of-range number per column
  // The columns reserve the line count (a bound on the rows: one memchr pass, at memory speed),
  // not the text's size over 2 fields' bytes, which for 4 columns reserved 9x the rows and spread a
  // streamed chunk's columns over heap pages never touched before.
  std::size_t lines = 1;
  for (const char *p = text.data() + pos, *end = text.data() + text.size();
       (p = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)))) != nullptr; ++p)
    ++lines;
  const std::size_t guess = std::min<std::size_t>(lines, std::size_t{1} << 24);
  for (auto& c : columns) c.values.reserve(guess);
  RecordReader reader(text, pos, line, source);
  std::vector<std::string_view> fields;
  std::vector<double> row(n_cols);
  bool all_numeric = true;  // no column demoted to text yet: the fast path applies
  const char* const end = text.data() + text.size();
  std::size_t n_rows = 0, record_line = 0;
  while (true) {
    if (all_numeric && reader.position() < text.size()) {
      if (const char* next = numeric_row(text.data() + reader.position(), end, n_cols, row.data())) {
        for (std::size_t j = 0; j < n_cols; ++j) columns[j].values.push_back(row[j]);
        ++n_rows;
        reader.skip_to(static_cast<std::size_t>(next - text.data()), 1);
        continue;
      }
    }
    if (!reader.next(fields, record_line)) break;
    if (fields.size() == 1 && fields[0].empty()) continue;  // a blank line
    if (fields.size() != n_cols)
      detail::raise<invalid_argument>(source, ": line ", record_line, " has ", fields.size(), " fields but the header has ",
                                      n_cols);
    for (std::size_t j = 0; j < n_cols; ++j) {
      Table::Column& c = columns[j];
      if (c.numeric) {
        double v = 0;
        const NumberStatus status = read_number(fields[j], v);
        if (status == NumberStatus::ok) {
          c.values.push_back(v);
          continue;
        }
        if (status == NumberStatus::overflow) {
          if (overflow[j].empty())
            overflow[j] = detail::concat("line ", record_line, ", column '", header[j], "': '", fields[j],
                                         "' is outside the range of a double (|x| <= 1.7976931348623157e308)");
          c.values.push_back(0.0);
          continue;
        }
        // Demote: the earlier cells come back from the text with their exact spelling.
        c.numeric = false;
        all_numeric = false;
        c.first_text = detail::concat("line ", record_line, ": '", fields[j], "'");
        c.cells = source_cells(text, data_offset, data_line, j, n_rows, source);
        c.values = {};
      }
      c.cells.emplace_back(fields[j]);
    }
    ++n_rows;
  }
  for (std::size_t j = 0; j < n_cols; ++j)
    if (columns[j].numeric && !overflow[j].empty()) detail::raise<invalid_argument>(source, ": ", overflow[j]);
  Table table;
  table.rows_ = n_rows;
  for (auto& name : header) table.append_name(std::move(name));
  for (std::size_t j = 0; j < n_cols; ++j) columns[j].source_field = j;
  table.columns_ = std::move(columns);
  table.source_text_ = std::move(owned);
  table.data_offset_ = bom + data_offset;
  table.data_line_ = data_line;
  return table;
}

Table parse_csv(std::string_view text, std::string_view source) {
  return parse_csv_owned(std::make_shared<const std::string>(text), source);
}

std::string read_file(const std::filesystem::path& path) {
  if (auto* outputs = OutputSet::current()) outputs->note_input(path);  // outputs may not alias inputs
  // POSIX calls rather than an ifstream: they give the OS reason (errno) for every failure,
  // and a folder is refused here instead of reading as an empty file.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) detail::raise<runtime_error>("cannot open '", path.string(), "' for reading: ", std::strerror(errno));
  struct FdCloser {
    int fd;
    ~FdCloser() { ::close(fd); }
  } closer{fd};
  struct stat info {};
  if (::fstat(fd, &info) != 0)
    detail::raise<runtime_error>("cannot read '", path.string(), "': ", std::strerror(errno));
  if (S_ISDIR(info.st_mode))
    detail::raise<runtime_error>("cannot read '", path.string(), "': ", std::strerror(EISDIR),
                                 " (a folder was given where a file is expected)");
  std::string content;
  if (S_ISREG(info.st_mode)) content.reserve(static_cast<std::size_t>(info.st_size));
  char buffer[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      detail::raise<runtime_error>("error while reading '", path.string(), "': ", std::strerror(errno));
    }
    content.append(buffer, static_cast<std::size_t>(n));
  }
  return content;
}

Table read_csv(const std::filesystem::path& path) {
  return parse_csv_owned(std::make_shared<const std::string>(read_file(path)), path.string());
}

std::string format_csv(const Table& table) {
  std::string out;
  const auto& names = table.names();
  for (std::size_t j = 0; j < names.size(); ++j) {
    if (j) out.push_back(',');
    append_cell(out, names[j]);
  }
  out.push_back('\n');
  std::vector<std::vector<std::string>> text_cols(names.size());
  std::vector<Vector> num_cols(names.size());
  for (std::size_t j = 0; j < names.size(); ++j) {
    if (table.is_numeric(j)) num_cols[j] = table.column(names[j]);
    else text_cols[j] = table.text(names[j]);
  }
  char buffer[64];
  for (std::size_t i = 0; i < table.rows(); ++i) {
    for (std::size_t j = 0; j < names.size(); ++j) {
      if (j) out.push_back(',');
      if (table.is_numeric(j)) {
        const auto r = std::to_chars(buffer, buffer + sizeof buffer, num_cols[j][static_cast<Index>(i)]);
        out.append(buffer, r.ptr);
      } else {
        append_cell(out, text_cols[j][i]);
      }
    }
    out.push_back('\n');
  }
  return out;
}

void write_csv(const std::filesystem::path& path, const Table& table) { write_file_atomic(path, format_csv(table)); }

void write_file_atomic(const std::filesystem::path& path, std::string_view content) {
  // The policy lives in OutputSet: inside a command the write joins its all-or-nothing set;
  // alone (or inside a staged report folder) it is a set of one, committed at once.
  OutputSet* outputs = OutputSet::current();
  if (outputs && !outputs->inside_staged_folder(path)) {
    outputs->add(path, content);
    return;
  }
  OutputSet single;
  single.add(path, content);
  single.commit();
}

nlohmann::json read_json(const std::filesystem::path& path) { return parse_json(read_file(path), path.string()); }

void write_json(const std::filesystem::path& path, const nlohmann::json& value) {
  write_file_atomic(path, value.dump(2) + "\n");
}

int check_format(const nlohmann::json& doc, std::string_view format, int max_version, std::string_view where) {
  PHM_CHECK(doc.is_object(), where, "expected a JSON object");
  PHM_CHECK(doc.contains("format") && doc["format"].is_string(), where, "missing string field \"format\"");
  const auto got = doc["format"].get<std::string>();
  PHM_CHECK(got == format, where, "\"format\" is '", got, "' but '", format, "' was expected");
  PHM_CHECK(doc.contains("version") && doc["version"].is_number_integer(), where, "missing integer field \"version\"");
  const auto& v = doc["version"];
  // Compare in 64 bits: a narrowing get<int>() would read 4294967297 as 1.
  const bool in_range = v.is_number_unsigned() ? v.get<std::uint64_t>() <= static_cast<std::uint64_t>(max_version) &&
                                                     v.get<std::uint64_t>() >= 1
                                               : v.get<std::int64_t>() >= 1 && v.get<std::int64_t>() <= max_version;
  PHM_CHECK(in_range, where, "unsupported version ", v.dump(), " (this build reads 1..", max_version, ")");
  return static_cast<int>(v.get<std::int64_t>());
}

}  // namespace phm::io
