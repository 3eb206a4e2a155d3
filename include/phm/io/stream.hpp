// phm::io — tables read and written in chunks of rows, so that a command's memory stays bounded
// whatever the input length (docs/io.md, "Streaming").
//
//   io::ChunkReader in(path, read_options);            // CSV with a header, or .npy: chunked
//   io::write_file_streamed(out_path, [&](io::OutputStream& s) {
//     io::ChunkWriter w(s, io::Format::csv);
//     io::Table chunk;
//     while (in.next(chunk)) w.write(process(chunk));
//     w.finish();
//   });
#ifndef PHM_IO_STREAM_HPP
#define PHM_IO_STREAM_HPP

#include <phm/io/formats.hpp>
#include <phm/io/npy.hpp>
#include <phm/io/output.hpp>

#include <cstddef>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace phm::io {

/**
 * @brief Reads a table as consecutive chunks of rows.
 *
 * Streamed (a bounded amount of the file in memory at a time): a comma CSV with a header row
 * (the io::Table reader, labels kept; blocks of whole records, quoted fields may span lines;
 * error messages give the file's own line numbers), and a .npy whose rows lie along the first
 * axis (1-D structured or plain, 2-D plain in C order). Every other input (headerless or
 * non-comma text, .npz, .mat, HDF5, WAV/FLAC, Fortran-order .npy) is read whole by
 * read_recording() and handed out in chunks of the same size: streamed() is then false.
 * Column kinds may differ between chunks of a CSV (a column numeric in one block may hold text in
 * another); text() keeps every cell's spelling either way.
 */
class ChunkReader {
 public:
  /// @throws as read_recording() for the whole-file formats; for streamed ones, the header errors
  ///         at once and the data errors from next().
  ChunkReader(const std::filesystem::path& path, const ReadOptions& options, std::size_t chunk_rows = 65536);
  ~ChunkReader();
  ChunkReader(const ChunkReader&) = delete;
  ChunkReader& operator=(const ChunkReader&) = delete;

  /// The next rows (at most chunk_rows, at least one); false once the input is exhausted.
  bool next(Table& chunk);
  [[nodiscard]] bool streamed() const noexcept;
  /// The sampling rate the file states (whole-file formats only; see Recording).
  [[nodiscard]] const std::optional<double>& sample_rate() const noexcept;
  /// Rows handed out so far.
  [[nodiscard]] std::size_t rows_read() const noexcept;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/**
 * @brief Writes chunks of rows as one CSV or .npy file into an OutputStream.
 *
 * CSV: the header with the first chunk, then each chunk's rows (text cells as they are, numbers
 * shortest round-trip). `.npy`: a structured array of '<f8' fields whose header is written with
 * the first chunk and its row count filled in by finish(); a text column cannot be streamed to
 * .npy (its width is known only at the end) and is refused. Every chunk must have the first
 * chunk's column names.
 */
class ChunkWriter {
 public:
  /// @throws phm::invalid_argument unless `format` is csv or npy.
  ChunkWriter(OutputStream& out, Format format);
  /// @throws phm::invalid_argument for other column names than the first chunk's, or a text column in .npy.
  void write(const Table& chunk);
  /// Completes the file (the .npy row count; the CSV header of an empty table).
  void finish(const std::vector<std::string>& names_if_empty = {});

 private:
  OutputStream& out_;
  Format format_;
  std::vector<std::string> names_;
  std::size_t rows_ = 0;
  std::size_t header_size_ = 0;
  bool started_ = false;
  std::string buffer_;
  void start(const Table& chunk);
};

/// The rows [begin, end) of `table` as a table (numbers copied, text cells as text()).
[[nodiscard]] Table slice_rows(const Table& table, std::size_t begin, std::size_t end);

/// A .npy file whose rows are structured records, read into a table with one pass over the
/// file's bytes (mapped, not copied); other .npy layouts go through parse_npy().
[[nodiscard]] Table read_npy_table(const std::filesystem::path& path, const std::string& name);

}  // namespace phm::io

#endif  // PHM_IO_STREAM_HPP
