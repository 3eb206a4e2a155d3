// NumPy .npy / .npz (phm/io/npy.hpp; the .npz archive itself is read by src/io/npz.cpp). The layout follows numpy/lib/format.py: the magic
// "\x93NUMPY", a version byte pair, a little-endian header length (2 bytes in 1.0, 4 in
// 2.0/3.0), a Python dict literal {'descr', 'fortran_order', 'shape'} padded with spaces
// to a multiple of 64 bytes and ended by '\n', then the raw items.
#include <phm/io.hpp>
#include <phm/io/npy.hpp>

#include "backend.hpp"
#include "column_names.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <limits>


namespace phm::io {

namespace {

constexpr std::string_view magic = "\x93NUMPY";

// A cursor over the header dict: just enough of Python's literal syntax for NumPy headers.
class HeaderParser {
 public:
  HeaderParser(std::string_view text, std::string_view source) : s_(text), source_(source) {}

  void skip() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\t')) ++i_;
  }
  bool accept(char c) {
    skip();
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  void expect(char c) {
    if (!accept(c)) fail(detail::concat("expected '", c, "'"));
  }
  [[nodiscard]] bool peek(char c) {
    skip();
    return i_ < s_.size() && s_[i_] == c;
  }
  std::string string() {
    skip();
    if (i_ >= s_.size() || (s_[i_] != '\'' && s_[i_] != '"')) fail("expected a string");
    const char quote = s_[i_++];
    std::string out;
    while (i_ < s_.size() && s_[i_] != quote) {
      char c = s_[i_++];
      if (c == '\\') {
        if (i_ >= s_.size()) break;
        c = s_[i_++];
        if (c != '\\' && c != '\'' && c != '"') fail("unsupported escape in a string");
      }
      out.push_back(c);
    }
    if (i_ >= s_.size()) fail("unterminated string");
    ++i_;
    return out;
  }
  std::size_t integer() {
    skip();
    std::size_t v = 0;
    const auto r = std::from_chars(s_.data() + i_, s_.data() + s_.size(), v);
    if (r.ec != std::errc()) fail("expected a non-negative integer");
    i_ = static_cast<std::size_t>(r.ptr - s_.data());
    if (i_ < s_.size() && s_[i_] == 'L') ++i_;  // Python 2 long
    return v;
  }
  bool boolean() {
    skip();
    if (s_.substr(i_, 4) == "True") {
      i_ += 4;
      return true;
    }
    if (s_.substr(i_, 5) == "False") {
      i_ += 5;
      return false;
    }
    fail("expected True or False");
  }
  [[noreturn]] void fail(std::string_view what) const {
    detail::raise<invalid_argument>(source_, ": malformed .npy header: ", what, " at character ", i_, " of '",
                                    s_.substr(0, 200), "'");
  }

 private:
  std::string_view s_;
  std::string_view source_;
  std::size_t i_ = 0;
};

NpyField parse_descr(const std::string& d, std::string_view source) {
  NpyField f;
  if (d.size() < 2) detail::raise<invalid_argument>(source, ": unsupported .npy dtype '", d, "'");
  std::size_t k = 0;
  if (d[0] == '<' || d[0] == '>' || d[0] == '|' || d[0] == '=') {
    f.big_endian = d[0] == '>' || (d[0] == '=' && std::endian::native == std::endian::big);
    k = 1;
  }
  f.kind = d[k];
  std::size_t n = 0;
  const auto r = std::from_chars(d.data() + k + 1, d.data() + d.size(), n);
  if (r.ec != std::errc() || r.ptr != d.data() + d.size())
    detail::raise<invalid_argument>(source, ": unsupported .npy dtype '", d, "'");
  bool ok = false;
  switch (f.kind) {
    case 'f': ok = n == 4 || n == 8; break;
    case 'i':
    case 'u': ok = n == 1 || n == 2 || n == 4 || n == 8; break;
    case 'b': ok = n == 1; break;
    case 'U': ok = n > 0; n *= 4; break;
    default: ok = false;
  }
  if (!ok)
    detail::raise<invalid_argument>(source, ": unsupported .npy dtype '", d,
                                    "' (phm reads float32/64, integers, bool and unicode text)");
  f.size = n;
  return f;
}

template <class T>
T load(const unsigned char* p, bool swap) noexcept {
  T v;
  std::memcpy(&v, p, sizeof v);
  if (swap) {
    unsigned char b[sizeof(T)];
    std::memcpy(b, &v, sizeof v);
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
    std::memcpy(&v, b, sizeof v);
  }
  return v;
}

double item_value(const NpyField& f, const unsigned char* p) noexcept {
  const bool swap = f.big_endian != (std::endian::native == std::endian::big);
  switch (f.kind) {
    case 'f': return f.size == 8 ? load<double>(p, swap) : static_cast<double>(load<float>(p, swap));
    case 'b': return *p != 0 ? 1.0 : 0.0;
    case 'i':
      switch (f.size) {
        case 1: return static_cast<double>(static_cast<std::int8_t>(*p));
        case 2: return static_cast<double>(load<std::int16_t>(p, swap));
        case 4: return static_cast<double>(load<std::int32_t>(p, swap));
        default: return static_cast<double>(load<std::int64_t>(p, swap));
      }
    default:
      switch (f.size) {
        case 1: return static_cast<double>(*p);
        case 2: return static_cast<double>(load<std::uint16_t>(p, swap));
        case 4: return static_cast<double>(load<std::uint32_t>(p, swap));
        default: return static_cast<double>(load<std::uint64_t>(p, swap));
      }
  }
}

void append_utf8(std::string& out, std::uint32_t c) {
  if (c < 0x80) {
    out.push_back(static_cast<char>(c));
  } else if (c < 0x800) {
    out.push_back(static_cast<char>(0xC0 | (c >> 6)));
    out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
  } else if (c < 0x10000) {
    out.push_back(static_cast<char>(0xE0 | (c >> 12)));
    out.push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
  } else {
    out.push_back(static_cast<char>(0xF0 | (c >> 18)));
    out.push_back(static_cast<char>(0x80 | ((c >> 12) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | ((c >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (c & 0x3F)));
  }
}

std::string item_text(const NpyField& f, const unsigned char* p) {
  const bool swap = f.big_endian != (std::endian::native == std::endian::big);
  std::string out;
  for (std::size_t k = 0; k < f.size; k += 4) {
    const std::uint32_t c = load<std::uint32_t>(p + k, swap);
    if (c == 0) break;
    append_utf8(out, c > 0x10FFFF ? 0xFFFD : c);
  }
  return out;
}

using Header = NpyHeader;

std::vector<NpyField> parse_fields(HeaderParser& p, std::string_view source) {
  std::vector<NpyField> fields;
  if (!p.accept('[')) {
    fields.push_back(parse_descr(p.string(), source));
    return fields;
  }
  std::size_t offset = 0;
  while (!p.accept(']')) {
    p.expect('(');
    const std::string name = p.string();
    p.expect(',');
    if (p.peek('[')) p.fail("nested structured dtypes are not supported");
    NpyField f = parse_descr(p.string(), source);
    if (p.accept(',')) {
      if (!p.peek(')')) p.fail("sub-array fields are not supported");
    }
    p.expect(')');
    f.name = name.empty() ? std::to_string(fields.size() + 1) : name;
    f.offset = offset;
    offset += f.size;
    fields.push_back(std::move(f));
    (void)p.accept(',');
  }
  if (fields.empty()) p.fail("a structured dtype without fields");
  return fields;
}

Header parse_header(std::string_view bytes, std::string_view source) {
  if (bytes.size() < 10 || bytes.substr(0, 6) != magic)
    detail::raise<invalid_argument>(source, ": not a .npy file (the magic \\x93NUMPY is missing)");
  const auto major = static_cast<unsigned char>(bytes[6]);
  std::size_t length = 0, start = 0;
  const auto* u = reinterpret_cast<const unsigned char*>(bytes.data());
  if (major == 1) {
    length = std::size_t{u[8]} | (std::size_t{u[9]} << 8);
    start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) detail::raise<invalid_argument>(source, ": truncated .npy header");
    length = std::size_t{u[8]} | (std::size_t{u[9]} << 8) | (std::size_t{u[10]} << 16) | (std::size_t{u[11]} << 24);
    start = 12;
  } else {
    detail::raise<invalid_argument>(source, ": unsupported .npy version ", static_cast<int>(major), ".",
                                    static_cast<int>(u[7]), " (phm reads 1.0 to 3.0)");
  }
  if (length > bytes.size() - start)
    detail::raise<invalid_argument>(source, ": truncated .npy header (", length, " bytes announced, ",
                                    bytes.size() - start, " present)");
  HeaderParser p(bytes.substr(start, length), source);
  Header h;
  h.data_offset = start + length;
  bool have_descr = false, have_order = false, have_shape = false;
  p.expect('{');
  while (!p.accept('}')) {
    const std::string key = p.string();
    p.expect(':');
    if (key == "descr") {
      h.fields = parse_fields(p, source);
      have_descr = true;
    } else if (key == "fortran_order") {
      h.fortran = p.boolean();
      have_order = true;
    } else if (key == "shape") {
      p.expect('(');
      while (!p.accept(')')) {
        h.shape.push_back(p.integer());
        (void)p.accept(',');
      }
      have_shape = true;
    } else {
      p.fail(detail::concat("unknown key '", key, "'"));
    }
    (void)p.accept(',');
  }
  if (!have_descr || !have_order || !have_shape) p.fail("'descr', 'fortran_order' and 'shape' are required");
  for (const auto& f : h.fields) h.itemsize += f.size;
  return h;
}

std::size_t checked_count(const std::vector<std::size_t>& shape, std::size_t itemsize, std::string_view source) {
  std::size_t n = 1;
  for (const std::size_t d : shape) {
    if (d != 0 && n > std::numeric_limits<std::size_t>::max() / d)
      detail::raise<invalid_argument>(source, ": .npy shape overflows");
    n *= d;
  }
  if (itemsize != 0 && n > std::numeric_limits<std::size_t>::max() / itemsize)
    detail::raise<invalid_argument>(source, ": .npy shape overflows");
  return n;
}

// Position in C order of the element at Fortran-order position `k`.
std::size_t c_index_of_fortran(std::size_t k, const std::vector<std::size_t>& shape) {
  std::size_t c = 0, stride = 1;
  std::vector<std::size_t> idx(shape.size());
  for (std::size_t d = 0; d < shape.size(); ++d) {
    idx[d] = k % shape[d];
    k /= shape[d];
  }
  for (std::size_t d = shape.size(); d-- > 0;) {
    c += idx[d] * stride;
    stride *= shape[d];
  }
  return c;
}

std::string python_string(std::string_view s) {
  std::string out = "'";
  for (const char c : s) {
    if (c == '\\' || c == '\'') out.push_back('\\');
    out.push_back(c);
  }
  return out + "'";
}

// Magic, version, length and the dict padded so that the data starts at a multiple of 64
// (or at `total` bytes when the caller reserves room to rewrite the header in place).
std::string npy_preamble(const std::string& dict, bool utf8, std::size_t total = 0) {
  std::string header = dict;
  const std::size_t fixed = utf8 ? 12 : 10;
  if (total == 0) total = (fixed + header.size() + 1 + 63) / 64 * 64;
  header.append(total - fixed - header.size() - 1, ' ');
  header.push_back('\n');
  std::string out(magic);
  out.push_back(static_cast<char>(utf8 ? 3 : 1));
  out.push_back(0);
  const std::size_t n = header.size();
  out.push_back(static_cast<char>(n & 0xFF));
  out.push_back(static_cast<char>((n >> 8) & 0xFF));
  if (utf8) {
    out.push_back(static_cast<char>((n >> 16) & 0xFF));
    out.push_back(static_cast<char>((n >> 24) & 0xFF));
  }
  return out + header;
}

std::vector<std::uint32_t> code_points(std::string_view s) {
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    std::size_t len = b < 0x80 ? 1 : b < 0xE0 ? 2 : b < 0xF0 ? 3 : 4;
    if (i + len > s.size()) len = s.size() - i;
    std::uint32_t c = len == 1 ? b : len == 2 ? (b & 0x1Fu) : len == 3 ? (b & 0x0Fu) : (b & 0x07u);
    for (std::size_t k = 1; k < len; ++k) c = (c << 6) | (static_cast<unsigned char>(s[i + k]) & 0x3Fu);
    out.push_back(c);
    i += len;
  }
  return out;
}

void fill_plain(NpyArray& a, const Header& h, const unsigned char* data, std::size_t count) {
  const NpyField& f = h.fields.front();
  a.values.resize(count);
  if (f.kind == 'f' && f.size == 8 && !f.big_endian && std::endian::native == std::endian::little) {
    if (count != 0) std::memcpy(a.values.data(), data, count * 8);  // an empty vector may have a null data()
  } else {
    for (std::size_t k = 0; k < count; ++k) a.values[k] = item_value(f, data + k * f.size);
  }
  if (h.fortran && h.shape.size() > 1) {
    std::vector<double> c(count);
    for (std::size_t k = 0; k < count; ++k) c[c_index_of_fortran(k, h.shape)] = a.values[k];
    a.values = std::move(c);
  }
}

/// Structured records -> field-major values (and text). A little-endian '<f8' field on a
/// little-endian host is a strided 8-byte copy, the common case (numpy.save of a table).
void decode_fields(NpyArray& a, const Header& h, const unsigned char* data, std::size_t count) {
  a.values.resize(h.fields.size() * count);
  a.text.resize(h.fields.size());
  for (std::size_t j = 0; j < h.fields.size(); ++j) {
    const NpyField& f = h.fields[j];
    double* out = a.values.data() + j * count;
    const unsigned char* in = data + f.offset;
    if (f.kind == 'U') {
      a.text[j].reserve(count);
      for (std::size_t k = 0; k < count; ++k) a.text[j].push_back(item_text(f, in + k * h.itemsize));
    } else if (f.kind == 'f' && f.size == 8 && !f.big_endian && std::endian::native == std::endian::little) {
      for (std::size_t k = 0; k < count; ++k) std::memcpy(out + k, in + k * h.itemsize, 8);
    } else {
      for (std::size_t k = 0; k < count; ++k) out[k] = item_value(f, in + k * h.itemsize);
    }
  }
}

}  // namespace

NpyHeader parse_npy_header(std::string_view bytes, std::string_view source) { return parse_header(bytes, source); }

NpyArray decode_npy_records(const NpyHeader& h, const unsigned char* data, std::size_t records, std::string_view source) {
  NpyArray a;
  a.shape = h.shape;
  if (!a.shape.empty()) a.shape[0] = records;
  a.fields = h.fields;
  a.fortran_order = h.fortran;
  const std::size_t per_record = a.shape.size() > 1 ? checked_count({a.shape.begin() + 1, a.shape.end()}, 1, source) : 1;
  if (h.fields.front().name.empty()) {
    if (h.fields.front().kind == 'U') detail::raise<invalid_argument>(source, ": a .npy array of text has no numbers");
    fill_plain(a, h, data, records * per_record);
  } else {
    decode_fields(a, h, data, records);
  }
  return a;
}

std::size_t NpyArray::records() const noexcept {
  std::size_t n = 1;
  for (const std::size_t d : shape) n *= d;
  return n;
}

NpyArray parse_npy(std::string_view bytes, std::string_view source) {
  const Header h = parse_header(bytes, source);
  const std::size_t count = checked_count(h.shape, h.itemsize, source);
  const std::size_t need = count * h.itemsize, have = bytes.size() - h.data_offset;
  if (have != need)
    detail::raise<invalid_argument>(source, ": .npy data is ", have < need ? "truncated" : "longer than its shape", " (",
                                    have, " bytes for shape ", [&] {
                                      std::string s = "(";
                                      for (const auto d : h.shape) s += std::to_string(d) + ",";
                                      return s + ")";
                                    }(), ", ", need, " expected)");
  NpyArray a;
  a.shape = h.shape;
  a.fields = h.fields;
  a.fortran_order = h.fortran;
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data()) + h.data_offset;
  const bool structured = !h.fields.front().name.empty();
  if (!structured) {
    if (h.fields.front().kind == 'U') detail::raise<invalid_argument>(source, ": a .npy array of text has no numbers");
    fill_plain(a, h, data, count);
    return a;
  }
  if (h.fortran && h.shape.size() > 1)
    detail::raise<invalid_argument>(source, ": multi-dimensional Fortran-order structured arrays are not supported");
  decode_fields(a, h, data, count);
  return a;
}

NpyArray read_npy(const std::filesystem::path& path) { return parse_npy(read_file(path), path.string()); }

// .npz: libzip's reader is the module libphm_io_npz.so (src/io/npz.cpp; docs/io.md, "Backends").
std::vector<std::pair<std::string, NpyArray>> read_npz(const std::filesystem::path& path) {
  return detail::npz_backend(path.string()).read_file(path);
}

std::vector<std::pair<std::string, NpyArray>> read_npz(std::span<const std::byte> bytes, std::string_view source) {
  return detail::npz_backend(std::string(source)).read_bytes(bytes, source);
}

std::string format_npy(const Eigen::Ref<const Matrix>& values) {
  const auto rows = static_cast<std::size_t>(values.rows()), cols = static_cast<std::size_t>(values.cols());
  std::string out = npy_preamble("{'descr': '<f8', 'fortran_order': False, 'shape': (" + std::to_string(rows) + ", " +
                                     std::to_string(cols) + "), }",
                                 false);
  const std::size_t head = out.size();
  out.resize(head + rows * cols * 8);
  char* p = out.data() + head;
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j, p += 8) {
      const double v = values(static_cast<Index>(i), static_cast<Index>(j));
      std::memcpy(p, &v, 8);
    }
  return out;
}

std::string format_npy(const Table& table) {
  static_assert(std::endian::native == std::endian::little, "the .npy writer assumes a little-endian host");
  const auto& names = table.names();
  const std::size_t rows = table.rows(), cols = names.size();
  std::vector<Vector> numbers(cols);
  std::vector<std::vector<std::vector<std::uint32_t>>> text(cols);
  std::vector<std::size_t> width(cols, 8);
  std::string descr = "[";
  bool utf8 = false;
  for (std::size_t j = 0; j < cols; ++j) {
    for (const char c : names[j]) utf8 = utf8 || static_cast<unsigned char>(c) >= 0x80;
    if (table.is_numeric(j)) {
      numbers[j] = table.column(names[j]);
      descr.append("(").append(python_string(names[j])).append(", '<f8'), ");
    } else {
      std::size_t longest = 1;
      for (const auto& cell : table.text(names[j])) {
        text[j].push_back(code_points(cell));
        longest = std::max(longest, text[j].back().size());
      }
      width[j] = 4 * longest;
      descr.append("(").append(python_string(names[j])).append(", '<U").append(std::to_string(longest)).append("'), ");
    }
  }
  descr += "]";
  std::string out = npy_preamble("{'descr': " + descr + ", 'fortran_order': False, 'shape': (" + std::to_string(rows) +
                                     ",), }",
                                 utf8);
  std::size_t record = 0;
  for (const std::size_t w : width) record += w;
  const std::size_t head = out.size();
  out.resize(head + rows * record, '\0');
  char* p = out.data() + head;
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j) {
      if (table.is_numeric(j)) {
        std::memcpy(p, &numbers[j][static_cast<Index>(i)], 8);
      } else {
        const auto& cps = text[j][i];
        // An empty cell has no code-point storage (data() may be null): nothing to copy.
        if (!cps.empty()) std::memcpy(p, cps.data(), cps.size() * 4);
      }
      p += width[j];
    }
  return out;
}

std::string format_npy_f8_header(const std::vector<std::string>& names, std::size_t rows, std::size_t total_size) {
  bool utf8 = false;
  std::string descr = "[";
  for (const auto& n : names) {
    for (const char c : n) utf8 = utf8 || static_cast<unsigned char>(c) >= 0x80;
    descr.append("(").append(python_string(n)).append(", '<f8'), ");
  }
  descr += "]";
  const std::string dict = "{'descr': " + descr + ", 'fortran_order': False, 'shape': (" + std::to_string(rows) + ",), }";
  const std::size_t fixed = utf8 ? 12 : 10;
  // Room for a 20-digit row count, so that the header written first can be rewritten in place.
  const std::size_t total = total_size ? total_size : (fixed + dict.size() + 21 + 1 + 63) / 64 * 64;
  PHM_CHECK(total >= fixed + dict.size() + 1, "phm::io::format_npy_f8_header", "header does not fit in ", total, " bytes");
  return npy_preamble(dict, utf8, total);
}

void write_npy(const std::filesystem::path& path, const Table& table) { write_file_atomic(path, format_npy(table)); }

// Every column costs its name and bookkeeping, whatever it holds, and a (0, N) or (1, N) array
// declares N columns in a few bytes: fuzz_npy found 128-byte files taking seconds per 10^5 columns
// under the sanitizers. A 2-D array's columns are channels or features; real tables are far narrower.
void detail::check_npy_width(std::size_t cols, std::string_view source) {
  constexpr std::size_t max_npy_columns = 100'000;
  if (cols > max_npy_columns)
    detail::raise<invalid_argument>(source, ": a 2-D array of ", cols, " columns: phm reads at most ", max_npy_columns,
                                    " (one channel or feature per column); if the rows are the channels, save the "
                                    "transpose");
}

Table table_from_npy(const NpyArray& a, const std::string& name, std::string_view source) {
  Table t;
  if (a.structured()) {
    if (a.shape.size() != 1)
      detail::raise<invalid_argument>(source, ": a structured array must be 1-D to be read as a table");
    const std::size_t n = a.records();
    for (std::size_t j = 0; j < a.fields.size(); ++j) {
      if (a.fields[j].kind == 'U') t.add_column(a.fields[j].name, a.text[j]);
      else t.add_column(a.fields[j].name, Eigen::Map<const Vector>(a.values.data() + j * n, static_cast<Index>(n)));
    }
    return t;
  }
  if (a.shape.size() == 1) {
    t.add_column(name.empty() ? "1" : name, Eigen::Map<const Vector>(a.values.data(), static_cast<Index>(a.shape[0])));
    return t;
  }
  if (a.shape.size() != 2)
    detail::raise<invalid_argument>(source, ": a ", a.shape.size(), "-D array cannot be read as a table (1-D or 2-D only)");
  const auto rows = static_cast<Index>(a.shape[0]), cols = static_cast<Index>(a.shape[1]);
  const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> m(a.values.data(), rows,
                                                                                                   cols);
  // A (0, N) array declares N columns in a few bytes: each costs a name and its bookkeeping (about
  // 256 bytes) besides its values, so the table is checked against memory first.
  check_memory(static_cast<double>(cols) * (8.0 * static_cast<double>(rows) + 256.0),
               std::string(source) + ": a table of " + std::to_string(cols) + " columns", "read fewer columns");
  detail::check_npy_width(static_cast<std::size_t>(cols), source);
  t.reserve_columns(static_cast<std::size_t>(cols));
  // A (0, N) array has no storage (data() may be null); Eigen may not offset a null pointer per column.
  for (Index j = 0; j < cols; ++j)
    t.add_column(name.empty() ? std::to_string(j + 1) : name + ":" + std::to_string(j + 1),
                 rows == 0 ? Vector() : Vector(m.col(j)));
  return t;
}

}  // namespace phm::io
