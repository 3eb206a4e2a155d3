// phm::io recordings: one entry point for every file format phm reads (docs/io.md).
// A recording is a table of named channels plus what the file says about its sampling
// rate; the format comes from the extension or is given (`--format` in the tool).
#ifndef PHM_IO_FORMATS_HPP
#define PHM_IO_FORMATS_HPP

#include <phm/io/delimited.hpp>

#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace phm::io {

class Table;

enum class Format { automatic, csv, npy, npz, mat, hdf5, wav, flac };

/// "csv", "npy", "npz", "mat", "hdf5" (or "h5"), "wav", "flac", "auto".
/// @throws phm::invalid_argument listing the names.
[[nodiscard]] Format parse_format(std::string_view name);
[[nodiscard]] std::string_view to_string(Format format) noexcept;
/// `given` unless automatic; else from the extension (.csv/.txt/.tsv/.dat, .npy, .npz, .mat,
/// .h5/.hdf5/.hdf, .wav, .flac). @throws phm::invalid_argument for an unknown extension.
[[nodiscard]] Format format_of(const std::filesystem::path& path, Format given = Format::automatic);

struct ReadOptions {
  Format format = Format::automatic;
  /// Layout of text files. With the defaults a CSV with a header row keeps its text
  /// columns (labels); a headerless or non-comma file is read as numbers only.
  DelimitedOptions text;
  /// .mat / .npz: variable names, or a suffix that matches exactly one (`_DE_time`);
  /// HDF5: dataset paths (`/bearing1/acc`). Empty: every numeric variable or dataset whose
  /// row count is the largest in the file (scalars such as CWRU's `X097RPM` are left out).
  std::vector<std::string> variables;
};

/// A recording: the channels as table columns, and the sampling rate the file states
/// (WAV/FLAC header, HDF5 attribute `sample_rate` in Hz on the dataset or a parent group).
struct Recording {
  Table table;
  std::optional<double> sample_rate;
  std::string rate_origin;  ///< where sample_rate came from, for messages
};

/// Read any supported file. Missing optional libraries give phm::runtime_error naming the
/// Debian package; corrupt or truncated files, a missing variable or a wrong type give
/// phm::invalid_argument naming the file and the variable.
[[nodiscard]] Recording read_recording(const std::filesystem::path& path, const ReadOptions& options = {});
[[nodiscard]] Table read_table(const std::filesystem::path& path, const ReadOptions& options = {});

/// Read a recording from bytes in memory (a download, an archive member, a database blob) with
/// the same readers, checks and messages as the file version; `source` stands for the file name
/// in messages. `options.format` must be given (bytes have no extension). Nothing is written to
/// disk: HDF5 through libhdf5's core driver on a file image, WAV/FLAC through libsndfile's
/// virtual I/O, .npz through a libzip buffer source, CSV and .npy parsed in place. libmatio opens
/// files by name only, so a .mat is handed to it as an anonymous in-memory file (memfd_create).
/// @throws phm::invalid_argument for Format::automatic, and as the file version.
[[nodiscard]] Recording read_recording(std::span<const std::byte> bytes, const ReadOptions& options,
                                       std::string_view source = "<memory>");

/// Write a table as CSV or .npy (by extension unless `format` is given).
void write_table(const std::filesystem::path& path, const Table& table, Format format = Format::automatic);

/// The column `selector` names: exactly, else the only column ending with it.
/// @throws phm::invalid_argument listing the columns when none or several match.
[[nodiscard]] std::string resolve_column(const Table& table, std::string_view selector, std::string_view where);

/// Sampling rate by the documented precedence (docs/io.md): `given` (> 0, e.g. --fs) must
/// agree with the file's own rate when it states one; else the file's rate; else the
/// uniform step of `time_column` if the table has it. A time column with a gap or a jump
/// (a step off the median step by more than 1e-6 relative, or not increasing) is refused
/// naming the first offending row. No rate at all is an error, never a default.
[[nodiscard]] double sample_rate(const Recording& recording, double given, std::string_view time_column,
                                 std::string_view where);

/// 1 / step of a uniformly sampled time axis. @throws as for sample_rate.
[[nodiscard]] double rate_from_time_axis(const Eigen::Ref<const Vector>& t, std::string_view name,
                                         std::string_view where);

/**
 * @brief A uniform time axis checked as it is read in chunks (docs/io.md, "Sampling rate").
 *
 * The rate is fixed by the first rows (rate_from_time_axis() of `lead` stamps: the first
 * `lead_rows` of the file, or all of it when shorter), so that a command can start before the end
 * of the axis; check() is then given every row from the first one on, chunk by chunk, and refuses a
 * step off the reference step 1 / rate() by more than 1e-6 relative (the tolerance of
 * rate_from_time_axis) naming the data rows, as the whole-file check does. The rate can differ from
 * the whole-file rate (the mean step of the whole axis) within that tolerance.
 */
class StreamedTimeAxis {
 public:
  static constexpr Index lead_rows = 1024;
  /// @throws phm::invalid_argument as rate_from_time_axis() for the lead stamps.
  StreamedTimeAxis(const Eigen::Ref<const Vector>& lead, std::string name, std::string where);
  [[nodiscard]] double rate() const noexcept { return rate_; }
  /// The next stamps of the axis (the first call starts at data row 1).
  /// @throws phm::invalid_argument for a step that is not uniform, naming its rows.
  void check(const Eigen::Ref<const Vector>& stamps);

 private:
  std::string name_, where_;
  double rate_ = 0.0, step_ = 0.0, last_ = 0.0;
  std::size_t rows_ = 0;
};

}  // namespace phm::io

#endif  // PHM_IO_FORMATS_HPP
