// Input and output options every `phm` subcommand shares (docs/io.md): any supported file
// format by extension or --format, the layout of text files, and the column selector
// (name, or suffix such as _DE_time) that also picks the .mat variable / HDF5 dataset.
#ifndef PHM_EXAMPLES_PHM_INPUT_HPP
#define PHM_EXAMPLES_PHM_INPUT_HPP

#include <CLI/CLI.hpp>
#include <phm/io.hpp>

#include <string>
#include <vector>

namespace phm::cli {

struct InputOptions {
  std::string format = "auto";
  std::string delimiter;  ///< "", ",", ";", "tab", "space"
  bool no_header = false;
  bool header = false;
  std::string comment;
};

/// Adds --format, --delimiter, --header/--no-header and --comment to `cmd`.
void add_input_options(CLI::App* cmd, InputOptions& options);

/// Reads `path`. For .mat / .npz / HDF5 the `variables` (a command's --column) choose what
/// is read; other formats read every column.
/// The io::ReadOptions read_input() uses (for io::ChunkReader).
[[nodiscard]] io::ReadOptions input_read_options(const std::string& path, const InputOptions& options,
                                                 const std::vector<std::string>& variables);
[[nodiscard]] io::Recording read_input(const std::string& path, const InputOptions& options,
                                       const std::vector<std::string>& variables);

/// --resample HZ on a command that reads a recording (io::resample_table, libsamplerate): the
/// `channels` and the time column `time_column` (if the table has it, rebuilt at the new rate) of
/// `table`, converted from `fs` to `to_hz`. A label column is refused (labels cannot be resampled).
[[nodiscard]] io::Table resample_input(const io::Table& table, const std::vector<std::string>& channels, double fs,
                                       double to_hz, const std::string& time_column, const std::string& where);
/// Adds --resample HZ to `cmd` (0 = keep the recording's rate).
void add_resample_option(CLI::App* cmd, double& to_hz);

/// For a command that streams its input in chunks: freed chunk buffers stay in the heap (glibc
/// malloc would return every block above 128 KiB to the kernel with munmap, so each chunk's
/// buffers were fresh pages, zero-filled by the kernel on first touch: 1,300 page faults per
/// 1e6 rows of `gmm score`, docs/io.md). The peak resident memory is unchanged; a no-op off glibc.
void reuse_freed_chunk_buffers();

}  // namespace phm::cli

#endif  // PHM_EXAMPLES_PHM_INPUT_HPP
