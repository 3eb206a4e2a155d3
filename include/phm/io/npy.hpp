// NumPy's binary formats (the .npy format specification, numpy/lib/format.py, versions
// 1.0-3.0): .npy read and write, .npz (a zip of .npy files) read when phm was built with
// libzip (PHM_HAVE_LIBZIP). See docs/file_formats.md.
#ifndef PHM_IO_NPY_HPP
#define PHM_IO_NPY_HPP

#include <phm/core.hpp>

#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace phm::io {

class Table;

/// One field of a structured array (or the single field of a plain one).
struct NpyField {
  std::string name;   ///< empty for a plain array
  char kind = 'f';    ///< 'f' float, 'i' signed, 'u' unsigned, 'b' bool, 'U' unicode text
  std::size_t size = 8;      ///< bytes per item (for 'U': 4 x characters)
  bool big_endian = false;
  std::size_t offset = 0;    ///< within a record
};

/// A .npy array: numbers converted to double (text fields kept as UTF-8 strings).
struct NpyArray {
  std::vector<std::size_t> shape;         ///< as in the file
  std::vector<NpyField> fields;           ///< one for a plain array
  bool fortran_order = false;
  /// Plain array: prod(shape) values in C order. Structured: fields x records, field-major.
  std::vector<double> values;
  std::vector<std::vector<std::string>> text;  ///< structured 'U' fields, per field (empty otherwise)
  [[nodiscard]] bool structured() const noexcept { return !fields.empty() && !fields.front().name.empty(); }
  [[nodiscard]] std::size_t records() const noexcept;
};

/// Parse .npy bytes. @throws phm::invalid_argument naming `source` for a bad magic, a
/// header that is not a NumPy dict, an unsupported dtype (object, complex, ...), or data
/// shorter or longer than the shape says.
[[nodiscard]] NpyArray parse_npy(std::string_view bytes, std::string_view source = "<npy>");
[[nodiscard]] NpyArray read_npy(const std::filesystem::path& path);

/// The arrays of an .npz file (stored or deflate-compressed), by name without ".npy".
/// @throws phm::runtime_error if phm was built without libzip (naming the package).
[[nodiscard]] std::vector<std::pair<std::string, NpyArray>> read_npz(const std::filesystem::path& path);

/// A 2-D float64 array, C order, version 1.0 header.
[[nodiscard]] std::string format_npy(const Eigen::Ref<const Matrix>& values);
/// A table as a structured array, one record per row: numeric columns '<f8', text columns
/// '<U n' (n = longest cell), field names = column names. numpy.load(f)["rms"] reads a column.
[[nodiscard]] std::string format_npy(const Table& table);
void write_npy(const std::filesystem::path& path, const Table& table);

/// Columns of an array as a table: structured fields by name; a plain 1-D array is one
/// column named `name`; a plain 2-D array (N x C) gives columns "name:1".."name:C", or
/// "1".."C" when `name` is empty.
[[nodiscard]] Table table_from_npy(const NpyArray& array, const std::string& name, std::string_view source);

}  // namespace phm::io

#endif  // PHM_IO_NPY_HPP
