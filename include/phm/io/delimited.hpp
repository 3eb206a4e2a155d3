// phm::io delimited numeric text: the fast reader for recordings stored as text, e.g. the
// FEMTO / IEEE PHM 2012 snapshots (`9,39,39,65664,0.552,-0.146`, no header) and their
// `;`-separated temperature files. Every cell must be a number in the grammar of
// docs/file_formats.md ("Number grammar"); the result is one dense matrix.
#ifndef PHM_IO_DELIMITED_HPP
#define PHM_IO_DELIMITED_HPP

#include <phm/core.hpp>

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace phm::io {

struct DelimitedOptions {
  /// automatic: the first non-comment line is a header unless every field is a number.
  enum class Header { automatic, present, absent } header = Header::automatic;
  /// '\0' = detect among ',', ';', '\t', ' ' from the first lines (docs/file_formats.md).
  /// ' ' means "runs of blanks", with leading and trailing blanks ignored.
  char delimiter = '\0';
  /// Lines whose first character is `comment` are skipped; '\0' = none.
  char comment = '\0';
};

/// A numeric table: one column per field. Headerless inputs get the names "1".."N".
struct NumericTable {
  std::vector<std::string> names;
  Matrix values;              ///< rows x names.size()
  char delimiter = ',';       ///< the delimiter used (detected or given)
  bool had_header = false;    ///< whether the first line was taken as a header
};

/// Parse numeric delimited text. `source` names the input in error messages.
/// @throws phm::invalid_argument naming source, line and column for a cell that is not a
///         number, a row with another field count than the first, an empty input, an
///         invalid UTF-8 header (with its byte offset) or duplicate header names.
[[nodiscard]] NumericTable parse_delimited(std::string_view text, const DelimitedOptions& options = {},
                                           std::string_view source = "<text>");
/// Read and parse a file. @throws phm::runtime_error with the OS reason if it cannot be read.
[[nodiscard]] NumericTable read_delimited(const std::filesystem::path& path, const DelimitedOptions& options = {});

/// Parse one number of the documented grammar (docs/file_formats.md "Number grammar"):
/// optional blanks, an optional sign, decimal digits with an optional '.' and exponent, or
/// nan / inf / infinity (any case), optional blanks. Magnitudes below the smallest
/// subnormal become a signed zero (IEEE round to nearest); above DBL_MAX are refused.
enum class NumberStatus { ok, not_a_number, overflow };
[[nodiscard]] NumberStatus parse_number(std::string_view cell, double& out) noexcept;

namespace detail {

// Inside phm::io, `detail::raise` must keep meaning phm::detail::raise.
using ::phm::detail::concat;
using ::phm::detail::raise;

/// Where the data of a delimited text starts and how it is laid out.
struct DelimitedLayout {
  char delimiter = ',';
  bool had_header = false;
  std::vector<std::string> names;
  std::size_t data_offset = 0;  ///< byte offset of the first data line
  std::size_t data_line = 1;    ///< its 1-based line number
};

/// Detect delimiter and header from the beginning of `text` (BOM already removed).
[[nodiscard]] DelimitedLayout detect_layout(std::string_view text, const DelimitedOptions& options,
                                            std::string_view source);

/// Parse the complete lines of text[offset, end) into `out` (row-major, n_cols per row),
/// advancing `offset` and `line`. Stops early after `max_rows` rows (0 = no limit).
/// Returns the number of rows parsed. A final line without '\n' is parsed only if
/// `final_chunk` (so a streaming caller can carry it over to the next block).
std::size_t parse_delimited_rows(std::string_view text, std::size_t& offset, std::size_t& line, std::size_t n_cols,
                                 char delimiter, char comment, bool final_chunk, std::size_t max_rows,
                                 std::vector<double>& out, std::string_view source);

/// Offset of the first byte that is not valid UTF-8 in `text`, or npos.
[[nodiscard]] std::size_t invalid_utf8_offset(std::string_view text) noexcept;

/// `text` without a leading UTF-8 byte order mark (exactly EF BB BF).
[[nodiscard]] std::string_view strip_bom(std::string_view text) noexcept;

}  // namespace detail

}  // namespace phm::io

#endif  // PHM_IO_DELIMITED_HPP
