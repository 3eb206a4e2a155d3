// Numeric delimited text (phm/io/delimited.hpp). The hot loop parses each cell in place
// with fast_float (decimal.hpp), so no cell is copied; only a cell that fails the fast path is
// looked at again, by the full grammar (std::from_chars), to be accepted or reported.
#include <phm/io.hpp>

#include "column_names.hpp"
#include "decimal.hpp"
#include <phm/io/delimited.hpp>

#include <charconv>
#include <cfloat>
#include <cstring>
#include <system_error>

namespace phm::io {

namespace {

constexpr bool is_blank(char c) noexcept { return c == ' ' || c == '\t'; }
constexpr bool is_digit(char c) noexcept { return c >= '0' && c <= '9'; }

std::string_view trim_blanks(std::string_view s) noexcept {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

// The line starting at `begin`: its content (without '\r\n' / '\n') and the offset after it.
struct Line {
  std::string_view content;
  std::size_t next = 0;
  bool terminated = false;  // ended by '\n'
};

Line line_at(std::string_view text, std::size_t begin) noexcept {
  const char* base = text.data();
  const void* nl = std::memchr(base + begin, '\n', text.size() - begin);
  Line l;
  std::size_t end = text.size();
  if (nl != nullptr) {
    end = static_cast<std::size_t>(static_cast<const char*>(nl) - base);
    l.next = end + 1;
    l.terminated = true;
  } else {
    l.next = text.size();
  }
  if (end > begin && base[end - 1] == '\r') --end;
  l.content = text.substr(begin, end - begin);
  return l;
}

bool is_skipped(std::string_view content, char comment) noexcept {
  if (comment != '\0' && !content.empty() && content.front() == comment) return true;
  return trim_blanks(content).empty();
}

// A cell for an error message: at most 40 bytes, control and non-ASCII bytes as \xNN.
std::string printable(std::string_view cell) {
  std::string out;
  const std::size_t n = std::min<std::size_t>(cell.size(), 40);
  for (std::size_t i = 0; i < n; ++i) {
    const auto b = static_cast<unsigned char>(cell[i]);
    if (b < 0x20 || b >= 0x7f) {
      static constexpr char hex[] = "0123456789ABCDEF";
      out += "\\x";
      out.push_back(hex[b >> 4]);
      out.push_back(hex[b & 15]);
    } else {
      out.push_back(static_cast<char>(b));
    }
  }
  if (cell.size() > n) out += "...";
  return out;
}

// Fields of one line split at `delimiter` (' ' = runs of blanks), with RFC 4180 quotes
// removed; used for the header and the first lines only, never in the hot loop.
std::vector<std::string> split_fields(std::string_view content, char delimiter) {
  std::vector<std::string> fields;
  if (delimiter == ' ') {
    std::size_t i = 0;
    while (i < content.size()) {
      while (i < content.size() && is_blank(content[i])) ++i;
      if (i >= content.size()) break;
      std::string field;
      bool quoted = false;
      while (i < content.size() && (quoted || !is_blank(content[i]))) {
        if (content[i] == '"') {
          if (quoted && i + 1 < content.size() && content[i + 1] == '"') {
            field.push_back('"');
            ++i;
          } else {
            quoted = !quoted;
          }
        } else {
          field.push_back(content[i]);
        }
        ++i;
      }
      fields.push_back(std::move(field));
    }
    return fields;
  }
  std::string field;
  bool quoted = false;
  for (std::size_t i = 0; i < content.size(); ++i) {
    const char c = content[i];
    if (c == '"') {
      if (quoted && i + 1 < content.size() && content[i + 1] == '"') {
        field.push_back('"');
        ++i;
      } else {
        quoted = !quoted;
      }
    } else if (c == delimiter && !quoted) {
      fields.push_back(std::string(trim_blanks(field)));
      field.clear();
    } else {
      field.push_back(c);
    }
  }
  fields.push_back(std::string(trim_blanks(field)));
  return fields;
}

std::size_t count_outside_quotes(std::string_view content, char c) noexcept {
  std::size_t n = 0;
  bool quoted = false;
  for (const char x : content) {
    if (x == '"') quoted = !quoted;
    else if (x == c && !quoted) ++n;
  }
  return n;
}

bool has_inner_blank(std::string_view content) noexcept {
  const std::string_view t = trim_blanks(content);
  for (const char c : t)
    if (is_blank(c)) return true;
  return false;
}

// Delimiter detection (docs/file_formats.md): a candidate must occur in every sampled line.
// ',' and ';' both present everywhere means ';' separates and ',' is a decimal mark.
char detect_delimiter(const std::vector<std::string_view>& sample) {
  const auto everywhere = [&](char c) {
    for (const auto& l : sample)
      if (count_outside_quotes(l, c) == 0) return false;
    return true;
  };
  const bool comma = everywhere(','), semicolon = everywhere(';');
  if (semicolon) return ';';
  if (comma) return ',';
  if (everywhere('\t')) return '\t';
  for (const auto& l : sample)
    if (has_inner_blank(l)) return ' ';
  return ',';  // one column
}

[[noreturn]] void raise_field_count(std::string_view source, std::size_t line, std::size_t got, std::size_t want) {
  detail::raise<invalid_argument>(source, ": line ", line, " has ", got, " fields but ", want,
                                  " were expected (from the first line)");
}

[[noreturn]] void raise_cell(std::string_view source, std::size_t line, std::size_t column, std::string_view cell,
                             NumberStatus status) {
  if (status == NumberStatus::overflow)
    detail::raise<invalid_argument>(source, ": line ", line, ", column ", column, ": '", printable(cell),
                                    "' is outside the range of a double (|x| <= 1.7976931348623157e308)");
  if (trim_blanks(cell).empty())
    detail::raise<invalid_argument>(source, ": line ", line, ", column ", column, ": empty cell (a number is required)");
  detail::raise<invalid_argument>(source, ": line ", line, ", column ", column, ": '", printable(cell),
                                  "' is not a number");
}

}  // namespace

NumberStatus parse_number(std::string_view cell, double& out) noexcept {
  cell = trim_blanks(cell);
  bool negative = false;
  if (!cell.empty() && (cell.front() == '+' || cell.front() == '-')) {
    negative = cell.front() == '-';
    cell.remove_prefix(1);
  }
  // One sign only: from_chars would read the '-' of "+-1.5" as the number's own sign.
  if (cell.empty() || cell.front() == '+' || cell.front() == '-') return NumberStatus::not_a_number;
  const char* first = cell.data();
  const char* last = first + cell.size();
  const bool word = !is_digit(cell.front()) && cell.front() != '.';
  if (word) {
    // nan, inf, infinity in any case; from_chars would also take "nan(chars)".
    if (cell.size() != 3 && cell.size() != 8) return NumberStatus::not_a_number;
  }
  double value = 0;
  const auto r = std::from_chars(first, last, value);
  if (r.ptr != last) return NumberStatus::not_a_number;
  if (r.ec == std::errc::result_out_of_range) {
    // Tell overflow from underflow by reading it in the wider long double range.
    long double wide = 0;
    const auto w = std::from_chars(first, last, wide);
    if (w.ec == std::errc() && wide > static_cast<long double>(DBL_MAX)) return NumberStatus::overflow;
    if (w.ec == std::errc() && wide < static_cast<long double>(DBL_MIN)) {
      out = negative ? -0.0 : 0.0;
      return NumberStatus::ok;
    }
    return NumberStatus::overflow;
  }
  if (r.ec != std::errc()) return NumberStatus::not_a_number;
  out = negative ? -value : value;
  return NumberStatus::ok;
}

namespace detail {

std::string_view strip_bom(std::string_view text) noexcept {
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF && static_cast<unsigned char>(text[1]) == 0xBB &&
      static_cast<unsigned char>(text[2]) == 0xBF)
    text.remove_prefix(3);
  return text;
}

std::size_t invalid_utf8_offset(std::string_view text) noexcept {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  std::size_t i = 0;
  while (i < n) {
    const unsigned char b = s[i];
    if (b < 0x80) {
      ++i;
      continue;
    }
    std::size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // range of the second byte (RFC 3629 table)
    if (b >= 0xC2 && b <= 0xDF) len = 2;
    else if (b >= 0xE0 && b <= 0xEF) {
      len = 3;
      if (b == 0xE0) lo = 0xA0;
      if (b == 0xED) hi = 0x9F;  // no UTF-16 surrogates
    } else if (b >= 0xF0 && b <= 0xF4) {
      len = 4;
      if (b == 0xF0) lo = 0x90;
      if (b == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    if (i + len > n) return i;
    if (s[i + 1] < lo || s[i + 1] > hi) return i;
    for (std::size_t k = 2; k < len; ++k)
      if (s[i + k] < 0x80 || s[i + k] > 0xBF) return i;
    i += len;
  }
  return std::string_view::npos;
}

DelimitedLayout detect_layout(std::string_view text, const DelimitedOptions& options, std::string_view source) {
  // Sample the first non-skipped lines: the first may be a header.
  constexpr std::size_t sample_size = 8;
  std::vector<std::string_view> sample;
  std::size_t first_offset = 0, first_line = 0, first_next = 0;
  std::size_t offset = 0, line = 1;
  while (offset < text.size() && sample.size() < sample_size) {
    const Line l = line_at(text, offset);
    if (!is_skipped(l.content, options.comment)) {
      if (sample.empty()) {
        first_offset = offset;
        first_line = line;
        first_next = l.next;
      }
      sample.push_back(l.content);
    }
    offset = l.next;
    ++line;
  }
  if (sample.empty()) detail::raise<invalid_argument>(source, ": empty input (no data lines)");

  DelimitedLayout layout;
  layout.delimiter = options.delimiter != '\0' ? options.delimiter : detect_delimiter(sample);
  std::vector<std::string> first = split_fields(sample.front(), layout.delimiter);
  switch (options.header) {
    case DelimitedOptions::Header::present: layout.had_header = true; break;
    case DelimitedOptions::Header::absent: layout.had_header = false; break;
    case DelimitedOptions::Header::automatic: {
      double ignored = 0;
      for (const auto& f : first)
        if (parse_number(f, ignored) == NumberStatus::not_a_number) layout.had_header = true;
      break;
    }
  }
  if (layout.had_header) {
    const std::size_t bad = invalid_utf8_offset(sample.front());
    if (bad != std::string_view::npos)
      detail::raise<invalid_argument>(source, ": the header (line ", first_line, ") is not valid UTF-8: byte 0x",
                                      printable(sample.front().substr(bad, 1)).substr(2), " at byte offset ",
                                      first_offset + bad, " of the file (re-save it as UTF-8)");
    for (std::size_t j = 0; j < first.size(); ++j)
      if (first[j].empty())
        detail::raise<invalid_argument>(source, ": header column ", j + 1, " (line ", first_line, ") has no name");
    if (const auto dup = detail::first_duplicate(first))
      detail::raise<invalid_argument>(source, ": duplicate column name '", first[dup->second], "' (columns ",
                                      dup->first + 1, " and ", dup->second + 1, ")");
    layout.names = std::move(first);
    layout.data_offset = first_next;
    layout.data_line = first_line + 1;
  } else {
    for (std::size_t j = 0; j < first.size(); ++j) layout.names.push_back(std::to_string(j + 1));
    layout.data_offset = 0;
    layout.data_line = 1;
  }
  return layout;
}

}  // namespace detail

namespace {

// One cell starting at p: the fast path reads it in place; anything else goes through the
// full grammar (parse_number) to be accepted or reported. Returns where the cell ends.
const char* read_cell(const char* p, const char* end, char delimiter, bool blanks, double& value, std::size_t line,
                      std::size_t column, std::string_view source) {
  if (const char* e = detail::read_decimal(p, end, value)) {
    if (blanks) {
      if (e == end || is_blank(*e)) return e;
    } else {
      while (e < end && is_blank(*e)) ++e;
      if (e == end || *e == delimiter) return e;
    }
  }
  const char* e = p;
  if (blanks) {
    while (e < end && !is_blank(*e)) ++e;
  } else {
    while (e < end && *e != delimiter) ++e;
  }
  const std::string_view cell(p, static_cast<std::size_t>(e - p));
  const NumberStatus status = parse_number(cell, value);
  if (status != NumberStatus::ok) raise_cell(source, line, column, cell, status);
  return e;
}

// The cells of one non-empty line, appended to `out`.
void read_row(std::string_view content, std::size_t n_cols, char delimiter, std::vector<double>& out, std::size_t line,
              std::string_view source) {
  const bool blanks = delimiter == ' ';
  const char* p = content.data();
  const char* const end = p + content.size();
  if (blanks) {
    while (p < end && is_blank(*p)) ++p;
    for (std::size_t column = 0; column < n_cols; ++column) {
      if (p == end) raise_field_count(source, line, column, n_cols);
      double value = 0;
      p = read_cell(p, end, delimiter, true, value, line, column + 1, source);
      out.push_back(value);
      while (p < end && is_blank(*p)) ++p;
    }
    if (p != end)
      raise_field_count(source, line, n_cols + split_fields(std::string_view(p, static_cast<std::size_t>(end - p)), ' ').size(),
                        n_cols);
    return;
  }
  for (std::size_t column = 0; column < n_cols; ++column) {
    double value = 0;
    const char* e = read_cell(p, end, delimiter, false, value, line, column + 1, source);
    out.push_back(value);
    if (e == end) {
      if (column + 1 < n_cols) raise_field_count(source, line, column + 1, n_cols);
      return;
    }
    p = e + 1;  // past the delimiter
  }
  std::size_t extra = 1;
  for (const char* q = p; q < end; ++q) extra += static_cast<std::size_t>(*q == delimiter);
  raise_field_count(source, line, n_cols + extra, n_cols);
}

}  // namespace

namespace detail {

// The hot loop. For each line: find its end once (memchr), then read the cells in place.
std::size_t parse_delimited_rows(std::string_view text, std::size_t& offset, std::size_t& line, std::size_t n_cols,
                                 char delimiter, char comment, bool final_chunk, std::size_t max_rows,
                                 std::vector<double>& out, std::string_view source) {
  std::size_t rows = 0;
  while (offset < text.size() && (max_rows == 0 || rows < max_rows)) {
    const Line l = line_at(text, offset);
    if (!l.terminated && !final_chunk) break;  // incomplete: wait for more input
    if (!is_skipped(l.content, comment)) {
      read_row(l.content, n_cols, delimiter, out, line, source);
      ++rows;
    }
    offset = l.next;
    ++line;
  }
  return rows;
}

}  // namespace detail

NumericTable parse_delimited(std::string_view text, const DelimitedOptions& options, std::string_view source) {
  text = detail::strip_bom(text);
  detail::DelimitedLayout layout = detail::detect_layout(text, options, source);
  const std::size_t n_cols = layout.names.size();
  std::vector<double> values;
  // A first guess of the row count from the first data line keeps reallocations rare.
  values.reserve(std::min<std::size_t>(text.size() / 4 + 16, std::size_t{1} << 26));
  std::size_t offset = layout.data_offset, line = layout.data_line;
  const std::size_t rows = detail::parse_delimited_rows(text, offset, line, n_cols, layout.delimiter, options.comment,
                                                        true, 0, values, source);
  NumericTable table;
  table.values = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      values.data(), static_cast<Index>(rows), static_cast<Index>(n_cols));
  table.names = std::move(layout.names);
  table.delimiter = layout.delimiter;
  table.had_header = layout.had_header;
  return table;
}

NumericTable read_delimited(const std::filesystem::path& path, const DelimitedOptions& options) {
  const std::string text = read_file(path);
  return parse_delimited(text, options, path.string());
}

}  // namespace phm::io
