// Shared input options of the `phm` tool (input.hpp).
#include "input.hpp"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include <cmath>

namespace phm::cli {

void add_input_options(CLI::App* cmd, InputOptions& o) {
  cmd->add_option("--format", o.format, "input format: auto (by extension), csv, npy, npz, mat, hdf5, wav, flac")
      ->capture_default_str();
  cmd->add_option("--delimiter", o.delimiter, "text input: ',', ';', 'tab' or 'space' (default: detected)");
  cmd->add_flag("--no-header", o.no_header, "text input has no header row (columns are named 1..N)");
  cmd->add_flag("--header", o.header, "text input's first line is a header even if it looks numeric");
  cmd->add_option("--comment", o.comment, "text input: skip lines starting with this character");
}

io::Recording read_input(const std::string& path, const InputOptions& o, const std::vector<std::string>& variables) {
  return io::read_recording(path, input_read_options(path, o, variables));
}

io::ReadOptions input_read_options(const std::string& path, const InputOptions& o,
                                   const std::vector<std::string>& variables) {
  io::ReadOptions r;
  r.format = io::parse_format(o.format);
  if (o.header && o.no_header) throw invalid_argument("give at most one of --header and --no-header");
  if (o.header) r.text.header = io::DelimitedOptions::Header::present;
  if (o.no_header) r.text.header = io::DelimitedOptions::Header::absent;
  if (o.delimiter == "tab" || o.delimiter == "\\t") r.text.delimiter = '\t';
  else if (o.delimiter == "space") r.text.delimiter = ' ';
  else if (o.delimiter.size() == 1) r.text.delimiter = o.delimiter[0];
  else if (!o.delimiter.empty())
    throw invalid_argument("--delimiter must be one character, 'tab' or 'space', got '" + o.delimiter + "'");
  if (o.comment.size() > 1) throw invalid_argument("--comment must be one character, got '" + o.comment + "'");
  if (!o.comment.empty()) r.text.comment = o.comment[0];
  const io::Format f = io::format_of(path, r.format);
  if (f == io::Format::mat || f == io::Format::npz || f == io::Format::hdf5 || f == io::Format::npy) r.variables = variables;
  return r;
}

io::Table resample_input(const io::Table& table, const std::vector<std::string>& channels, double fs, double to_hz,
                         const std::string& time_column, const std::string& where) {
  if (!(to_hz > 0.0) || !std::isfinite(to_hz))
    throw invalid_argument(where + ": --resample must be a positive number of Hz, got " + io::format_number(to_hz));
  io::Table picked;
  if (table.has(time_column)) picked.add_column(time_column, table.column(time_column));
  for (const auto& c : channels)
    if (c != time_column) picked.add_column(c, table.column(c));
  return io::resample_table(picked, fs, to_hz, time_column, where);
}

void add_resample_option(CLI::App* cmd, double& to_hz) {
  cmd->add_option("--resample", to_hz,
                  "convert the recording to this rate [Hz] first (libsamplerate, best sinc; the whole file is read)");
}

void reuse_freed_chunk_buffers() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 256 << 20);  // blocks up to 256 MiB come from the heap
  mallopt(M_TRIM_THRESHOLD, 512 << 20);  // and the heap top is kept up to 512 MiB
#endif
}

}  // namespace phm::cli
