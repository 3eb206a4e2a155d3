// phm::io — the file formats of phm (docs/file_formats.md):
//  * signals, features, scores: CSV with one header row, one observation per row;
//    numbers are written in the shortest form that reads back to the same double;
//  * models and configurations: JSON objects with a "format" name and a "version".
// Every writer goes through write_file_atomic(): the content goes to a temporary file
// next to the target, which is renamed over it only when complete, so a failure never
// leaves a half-written output behind.
#ifndef PHM_IO_HPP
#define PHM_IO_HPP

#include <phm/core.hpp>
#include <phm/io/delimited.hpp>
#include <phm/io/json_reader.hpp>
#include <phm/io/output.hpp>

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <unordered_map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace phm::io {

/// A CSV file in memory: named columns, each either numeric or text.
/// A column is numeric when every one of its cells parses completely as a number.
class Table {
 public:
  Table() = default;

  [[nodiscard]] std::size_t rows() const noexcept { return rows_; }
  [[nodiscard]] std::size_t cols() const noexcept { return names_.size(); }
  [[nodiscard]] const std::vector<std::string>& names() const noexcept { return names_; }

  [[nodiscard]] bool has(std::string_view name) const noexcept;
  /// Position of column `name`. @throws phm::invalid_argument listing the available columns.
  [[nodiscard]] std::size_t index(std::string_view name) const;
  [[nodiscard]] bool is_numeric(std::size_t column) const;

  /// Values of numeric column `name`. @throws phm::invalid_argument if missing or text.
  [[nodiscard]] Vector column(std::string_view name) const;
  /// The values of numeric column number `column`, without a copy (valid while the table lives).
  /// @throws phm::invalid_argument if it holds text.
  [[nodiscard]] std::span<const double> values(std::size_t column) const;
  /// Cells of column `name` as text. A column read from CSV keeps its cells' original text
  /// (`007` stays `007`); a numeric column added in memory is formatted (format_number).
  [[nodiscard]] std::vector<std::string> text(std::string_view name) const;
  /// N x names.size() matrix of the given numeric columns, in that order.
  [[nodiscard]] Matrix matrix(const std::vector<std::string>& names) const;
  /// Every numeric column except those listed in `exclude`, with their names.
  [[nodiscard]] std::vector<std::string> numeric_names(const std::vector<std::string>& exclude = {}) const;

  /// Append a column. The first column fixes the row count; later ones must match it.
  void add_column(std::string name, const Eigen::Ref<const Vector>& values);
  void add_column(std::string name, std::vector<std::string> cells);
  /// Append a numeric column, taking `values` without a copy.
  void add_numeric_column(std::string name, std::vector<double>&& values);
  /// Room for `columns` columns in all, so that adding many (a wide `.npy` array) does not regrow.
  void reserve_columns(std::size_t columns);
  /// Append every column of `values`, named by `names`.
  void add_columns(const std::vector<std::string>& names, const Eigen::Ref<const Matrix>& values);

 private:
  struct Column {
    bool numeric = true;
    std::vector<double> values;      // when numeric
    std::vector<std::string> cells;  // when text
    std::size_t source_field = npos; // field index in source_ when read from CSV
    std::string first_text;          // when text: where it stopped being numeric (for messages)
  };
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  friend Table parse_csv_owned(std::shared_ptr<const std::string> text, std::string_view source,
                               std::size_t first_line);
  void check_new_column(const std::string& name, std::size_t length) const;
  const Column& get(std::string_view name) const;

  void append_name(std::string name);

  std::size_t rows_ = 0;
  std::vector<std::string> names_;
  // Column position by name: has()/index() in constant time, looked up by string_view without a
  // copy (a (0, N) `.npy` declares N columns; an ordered map spent most of a wide table's time in
  // string comparisons).
  struct NameHash {
    using is_transparent = void;
    std::size_t operator()(std::string_view s) const noexcept { return std::hash<std::string_view>{}(s); }
  };
  std::unordered_map<std::string, std::size_t, NameHash, std::equal_to<>> positions_;
  std::vector<Column> columns_;
  // The CSV text this table was parsed from (shared, never copied): text() of a numeric
  // column reads its cells back from it, so labels keep their exact spelling.
  std::shared_ptr<const std::string> source_text_;
  std::size_t data_offset_ = 0;
  std::size_t data_line_ = 1;
};

/// parse_csv on text the table may keep (no copy).
/// `first_line` is the line number of the header (> 1 when `text` is a header followed by a block
/// of a larger file, so that messages give the file's own line numbers).
[[nodiscard]] Table parse_csv_owned(std::shared_ptr<const std::string> text, std::string_view source,
                                    std::size_t first_line = 1);

/// Parse CSV text. `source` names the input in error messages (a path or "<stdin>").
/// Numbers follow the grammar of docs/file_formats.md (parse_number); a column is numeric
/// when all its cells are numbers.
/// @throws phm::invalid_argument on an empty input, a missing or duplicated header name, a
///         header that is not UTF-8 (with its byte offset), a row whose field count differs
///         from the header's (with its line number), or a number beyond the double range in
///         a numeric column (with its line and column).
[[nodiscard]] Table parse_csv(std::string_view text, std::string_view source = "<csv>");
/// Read and parse a CSV file. @throws phm::runtime_error if it cannot be read.
[[nodiscard]] Table read_csv(const std::filesystem::path& path);
/// Format as CSV (header row, then one row per observation).
[[nodiscard]] std::string format_csv(const Table& table);
/// Write a CSV file atomically.
void write_csv(const std::filesystem::path& path, const Table& table);

/// Shortest decimal text that reads back as exactly `value`.
[[nodiscard]] std::string format_number(double value);

/// Whole file as a string. @throws phm::runtime_error naming the path.
[[nodiscard]] std::string read_file(const std::filesystem::path& path);
/// Write `content` to `path` through a temporary file and a rename.
/// @throws phm::runtime_error naming the path; the target is untouched on failure.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

/// Deepest nesting of arrays and objects accepted in a JSON input (checked before parsing).
inline constexpr std::size_t json_max_depth = 256;
/// Parse JSON text. Nesting deeper than json_max_depth and numbers beyond the range of a double
/// are refused before the tree is built. @throws phm::invalid_argument naming `source`, the line,
/// the column and the key.
[[nodiscard]] nlohmann::json parse_json(std::string_view text, std::string_view source);
/// Read a JSON file (parse_json). @throws phm::invalid_argument on malformed JSON (with the position).
[[nodiscard]] nlohmann::json read_json(const std::filesystem::path& path);
/// A nlohmann exception as one readable line: "key 'columns[0]': type must be string, but is number".
[[nodiscard]] std::string json_error_message(const nlohmann::json::exception& e);
/// throw phm::invalid_argument("<path>: <message>") (the path is not repeated).
[[noreturn]] void raise_in_json_file(const std::filesystem::path& path, std::string_view message);
/// Run `interpret()` on a document read from `path`; every error it raises is reported as
/// "<path>: <key>: <problem>" (phm::invalid_argument).
template <class Interpret>
auto in_json_file(const std::filesystem::path& path, Interpret&& interpret) {
  try {
    return interpret();
  } catch (const nlohmann::json::exception& e) {
    raise_in_json_file(path, json_error_message(e));
  } catch (const invalid_argument& e) {
    raise_in_json_file(path, e.what());
  }
}
/// Read a JSON file and interpret it with `interpret(doc)` (errors as in_json_file()).
template <class Interpret>
auto read_json(const std::filesystem::path& path, Interpret&& interpret) {
  const nlohmann::json doc = read_json(path);
  return in_json_file(path, [&] { return interpret(doc); });
}
/// Write pretty-printed JSON atomically.
void write_json(const std::filesystem::path& path, const nlohmann::json& value);

/// Check that `doc` is an object with "format" == `format` and an integer "version" not
/// above `max_version`; returns the version. `where` prefixes error messages.
int check_format(const nlohmann::json& doc, std::string_view format, int max_version, std::string_view where);

}  // namespace phm::io

#include <phm/io/formats.hpp>
#include <phm/io/npy.hpp>
#include <phm/io/resample.hpp>
#include <phm/io/stream.hpp>

#endif  // PHM_IO_HPP
