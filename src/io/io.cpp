// Implementation of phm::io (CSV tables, atomic writes, JSON files).
#include <phm/io.hpp>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <system_error>

namespace phm::io {

namespace {

bool parse_double(std::string_view cell, double& out) {
  // Leading/trailing blanks are tolerated; from_chars itself rejects a leading '+'.
  while (!cell.empty() && (cell.front() == ' ' || cell.front() == '\t')) cell.remove_prefix(1);
  while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\t')) cell.remove_suffix(1);
  if (!cell.empty() && cell.front() == '+') cell.remove_prefix(1);
  if (cell.empty()) return false;
  const auto* end = cell.data() + cell.size();
  const auto result = std::from_chars(cell.data(), end, out);
  return result.ec == std::errc() && result.ptr == end;
}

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

bool Table::has(std::string_view name) const noexcept {
  return std::find(names_.begin(), names_.end(), name) != names_.end();
}

std::size_t Table::index(std::string_view name) const {
  const auto it = std::find(names_.begin(), names_.end(), name);
  if (it == names_.end()) {
    std::string available;
    for (const auto& n : names_) available += (available.empty() ? "" : ", ") + n;
    detail::raise<invalid_argument>("phm::io::Table: no column named '", name, "' (columns: ", available, ")");
  }
  return static_cast<std::size_t>(it - names_.begin());
}

bool Table::is_numeric(std::size_t column) const {
  PHM_CHECK(column < columns_.size(), "phm::io::Table::is_numeric", "column ", column, " out of range (",
            columns_.size(), " columns)");
  return columns_[column].numeric;
}

const Table::Column& Table::get(std::string_view name) const { return columns_[index(name)]; }

Vector Table::column(std::string_view name) const {
  const Column& c = get(name);
  PHM_CHECK(c.numeric, "phm::io::Table::column", "column '", name, "' is not numeric");
  return Eigen::Map<const Vector>(c.values.data(), static_cast<Index>(c.values.size()));
}

std::vector<std::string> Table::text(std::string_view name) const {
  const Column& c = get(name);
  if (!c.numeric) return c.cells;
  std::vector<std::string> out;
  out.reserve(c.values.size());
  for (const double v : c.values) out.push_back(format_number(v));
  return out;
}

Matrix Table::matrix(const std::vector<std::string>& names) const {
  Matrix m(static_cast<Index>(rows_), static_cast<Index>(names.size()));
  for (std::size_t j = 0; j < names.size(); ++j) m.col(static_cast<Index>(j)) = column(names[j]);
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
  names_.push_back(std::move(name));
  columns_.push_back(std::move(c));
}

void Table::add_column(std::string name, std::vector<std::string> cells) {
  check_new_column(name, cells.size());
  Column c;
  c.numeric = false;
  c.cells = std::move(cells);
  rows_ = c.cells.size();
  names_.push_back(std::move(name));
  columns_.push_back(std::move(c));
}

void Table::add_columns(const std::vector<std::string>& names, const Eigen::Ref<const Matrix>& values) {
  PHM_CHECK(static_cast<Index>(names.size()) == values.cols(), "phm::io::Table::add_columns", names.size(),
            " names for ", values.cols(), " columns");
  for (std::size_t j = 0; j < names.size(); ++j) add_column(names[j], values.col(static_cast<Index>(j)));
}

Table parse_csv(std::string_view text, std::string_view source) {
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF) text.remove_prefix(3);  // UTF-8 BOM
  std::size_t pos = 0, line = 1;
  std::vector<std::string> header;
  if (!next_record(text, pos, header, line, source) || (header.size() == 1 && header[0].empty()))
    detail::raise<invalid_argument>(source, ": empty CSV input (a header row is required)");
  for (std::size_t j = 0; j < header.size(); ++j) {
    if (header[j].empty()) detail::raise<invalid_argument>(source, ": header column ", j + 1, " has no name");
    for (std::size_t i = 0; i < j; ++i)
      if (header[i] == header[j]) detail::raise<invalid_argument>(source, ": duplicate column name '", header[j], "'");
  }
  const std::size_t n_cols = header.size();
  std::vector<std::vector<double>> numbers(n_cols);
  std::vector<std::vector<std::string>> cells(n_cols);
  std::vector<bool> numeric(n_cols, true);
  std::vector<std::string> fields;
  std::size_t n_rows = 0;
  while (true) {
    const std::size_t record_line = line;
    if (!next_record(text, pos, fields, line, source)) break;
    if (fields.size() == 1 && fields[0].empty()) continue;  // blank line
    if (fields.size() != n_cols)
      detail::raise<invalid_argument>(source, ": line ", record_line, " has ", fields.size(), " fields but the header has ",
                                      n_cols);
    for (std::size_t j = 0; j < n_cols; ++j) {
      double v = 0;
      if (numeric[j] && !parse_double(fields[j], v)) {
        numeric[j] = false;  // demote: keep the text of the rows seen so far
        cells[j].reserve(numbers[j].size() + 1);
        for (const double old : numbers[j]) cells[j].push_back(format_number(old));
        numbers[j].clear();
      }
      if (numeric[j]) numbers[j].push_back(v);
      else cells[j].push_back(std::move(fields[j]));
    }
    ++n_rows;
  }
  Table table;
  for (std::size_t j = 0; j < n_cols; ++j) {
    if (numeric[j]) table.add_column(header[j], Eigen::Map<const Vector>(numbers[j].data(), static_cast<Index>(n_rows)));
    else table.add_column(header[j], std::move(cells[j]));
  }
  return table;
}

std::string read_file(const std::filesystem::path& path) {
  if (auto* outputs = OutputSet::current()) outputs->note_input(path);  // outputs may not alias inputs
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) detail::raise<runtime_error>("cannot open '", path.string(), "' for reading: ", std::strerror(errno ? errno : ENOENT));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) detail::raise<runtime_error>("error while reading '", path.string(), "': ", std::strerror(errno ? errno : EIO));
  return std::move(ss).str();
}

Table read_csv(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  return parse_csv(text, path.string());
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
