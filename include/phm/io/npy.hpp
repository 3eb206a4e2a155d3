// NumPy's binary formats (the .npy format specification, numpy/lib/format.py, versions
// 1.0-3.0): .npy read and write, .npz (a zip of .npy files) read by libzip in the module
// libphm_io_npz.so, loaded on the first .npz read (docs/io.md, "Backends"). See docs/file_formats.md.
#ifndef PHM_IO_NPY_HPP
#define PHM_IO_NPY_HPP

#include <phm/core.hpp>

#include <cstddef>
#include <filesystem>
#include <span>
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

/// The header of a .npy file: the dtype's fields, the shape, the order and where the data start.
struct NpyHeader {
  std::vector<NpyField> fields;
  std::vector<std::size_t> shape;
  bool fortran = false;
  std::size_t data_offset = 0;  ///< bytes before the first item
  std::size_t itemsize = 0;     ///< bytes per record (all fields)
};

/// Parse the header from the first bytes of a .npy file (data may follow or not).
/// @throws phm::invalid_argument as parse_npy for a bad magic or header.
[[nodiscard]] NpyHeader parse_npy_header(std::string_view bytes, std::string_view source);
/// Decode `records` consecutive records (rows along the first axis, C order) that start at
/// `data`: the array a file of `records` rows would give (used to read a file in chunks).
/// Fortran order is only valid for the whole array (1-D or records = shape[0]).
[[nodiscard]] NpyArray decode_npy_records(const NpyHeader& header, const unsigned char* data, std::size_t records,
                                          std::string_view source);

/// Parse .npy bytes. @throws phm::invalid_argument naming `source` for a bad magic, a
/// header that is not a NumPy dict, an unsupported dtype (object, complex, ...), or data
/// shorter or longer than the shape says.
[[nodiscard]] NpyArray parse_npy(std::string_view bytes, std::string_view source = "<npy>");
[[nodiscard]] NpyArray read_npy(const std::filesystem::path& path);

/// The arrays of an .npz file (stored or deflate-compressed), by name without ".npy".
/// @throws phm::runtime_error if phm was built without libzip or its module libphm_io_npz.so is not
///         found (naming the package, or every folder searched and PHM_BACKEND_PATH).
[[nodiscard]] std::vector<std::pair<std::string, NpyArray>> read_npz(const std::filesystem::path& path);
/// The same from the bytes of an archive in memory (libzip reads them in place); `source` names
/// them in messages.
[[nodiscard]] std::vector<std::pair<std::string, NpyArray>> read_npz(std::span<const std::byte> bytes,
                                                                     std::string_view source = "<npz>");

/// A 2-D float64 array, C order, version 1.0 header.
[[nodiscard]] std::string format_npy(const Eigen::Ref<const Matrix>& values);
/// A table as a structured array, one record per row: numeric columns '<f8', text columns
/// '<U n' (n = longest cell), field names = column names. numpy.load(f)["rms"] reads a column.
[[nodiscard]] std::string format_npy(const Table& table);
void write_npy(const std::filesystem::path& path, const Table& table);
/// The header of a structured array of '<f8' fields `names` with `rows` records, padded to
/// `total_size` bytes (0: a multiple of 64 with room for a 20-digit row count, so that a header
/// written before the rows are counted can be rewritten in place with the same size).
[[nodiscard]] std::string format_npy_f8_header(const std::vector<std::string>& names, std::size_t rows,
                                               std::size_t total_size = 0);

/// Columns of an array as a table: structured fields by name; a plain 1-D array is one
/// column named `name`; a plain 2-D array (N x C) gives columns "name:1".."name:C", or
/// "1".."C" when `name` is empty.
[[nodiscard]] Table table_from_npy(const NpyArray& array, const std::string& name, std::string_view source);

}  // namespace phm::io

#endif  // PHM_IO_NPY_HPP
