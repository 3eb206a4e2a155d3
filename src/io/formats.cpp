// Dispatch of phm::io::read_recording by format, the text and .npz table readers and the sample
// rate rules. The binary formats go to their backend module, loaded on first use (backend.hpp).
#include "backend.hpp"
#include "recording_readers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <memory>
#include <span>

namespace phm::io {

namespace {

using detail::assemble;
using detail::pick;
using detail::variable_of;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

Table read_text(std::shared_ptr<const std::string> text, const std::string& where, const ReadOptions& o) {
  const std::string_view body = detail::strip_bom(*text);
  const bool defaults = o.text.header == DelimitedOptions::Header::automatic && o.text.comment == '\0' &&
                        (o.text.delimiter == '\0' || o.text.delimiter == ',');
  if (defaults && !body.empty()) {
    const detail::DelimitedLayout layout = detail::detect_layout(body, o.text, where);
    // A comma file with a header keeps its text columns (labels) through io::Table.
    if (layout.delimiter == ',' && layout.had_header) return parse_csv_owned(std::move(text), where);
  }
  const NumericTable n = parse_delimited(*text, o.text, where);
  Table t;
  t.add_columns(n.names, n.values);
  return t;
}

Table read_npz_table(const std::vector<std::pair<std::string, NpyArray>>& arrays, const std::string& where,
                     const ReadOptions& o) {
  std::vector<std::string> names;
  for (const auto& [name, a] : arrays) names.push_back(name);
  std::vector<std::string> chosen;
  for (const auto& s : o.variables) chosen.push_back(pick(names, variable_of(s), where, "array"));
  if (o.variables.empty()) {
    std::size_t longest = 0;
    for (const auto& [name, a] : arrays)
      if (!a.structured() && !a.shape.empty()) longest = std::max(longest, a.shape[0]);
    for (const auto& [name, a] : arrays)
      if (!a.structured() && !a.shape.empty() && a.shape[0] == longest && longest > 1) chosen.push_back(name);
  }
  Table t;
  for (const auto& c : chosen) {
    const auto it = std::find_if(arrays.begin(), arrays.end(), [&](const auto& p) { return p.first == c; });
    const Table part = table_from_npy(it->second, c, where + ":" + c);
    for (const auto& n : part.names()) {
      if (!t.names().empty() && part.rows() != t.rows())
        detail::raise<invalid_argument>(where, ": array '", c, "' has ", part.rows(), " rows but the others have ",
                                        t.rows());
      if (part.is_numeric(part.index(n))) t.add_column(n, part.column(n));
      else t.add_column(n, part.text(n));
    }
  }
  return t;
}

// The module reading `f` (mat, hdf5, wav/flac), loaded on first use.
const detail::BackendEntry& backend_of(Format f, const std::string& where) {
  const detail::Backend b = f == Format::mat    ? detail::Backend::mat
                            : f == Format::hdf5 ? detail::Backend::hdf5
                                                : detail::Backend::sound;
  return detail::backend(b, where);
}

}  // namespace

Format parse_format(std::string_view name) {
  const std::string n = lower(std::string(name));
  if (n == "auto" || n.empty()) return Format::automatic;
  if (n == "csv" || n == "txt" || n == "text") return Format::csv;
  if (n == "npy") return Format::npy;
  if (n == "npz") return Format::npz;
  if (n == "mat") return Format::mat;
  if (n == "hdf5" || n == "h5") return Format::hdf5;
  if (n == "wav") return Format::wav;
  if (n == "flac") return Format::flac;
  detail::raise<invalid_argument>("--format: unknown format '", name, "' (auto, csv, npy, npz, mat, hdf5, wav, flac)");
}

std::string_view to_string(Format f) noexcept {
  switch (f) {
    case Format::csv: return "csv";
    case Format::npy: return "npy";
    case Format::npz: return "npz";
    case Format::mat: return "mat";
    case Format::hdf5: return "hdf5";
    case Format::wav: return "wav";
    case Format::flac: return "flac";
    default: return "auto";
  }
}

Format format_of(const std::filesystem::path& path, Format given) {
  if (given != Format::automatic) return given;
  const std::string ext = lower(path.extension().string());
  if (ext == ".csv" || ext == ".txt" || ext == ".tsv" || ext == ".dat" || ext.empty()) return Format::csv;
  if (ext == ".npy") return Format::npy;
  if (ext == ".npz") return Format::npz;
  if (ext == ".mat") return Format::mat;
  if (ext == ".h5" || ext == ".hdf5" || ext == ".hdf") return Format::hdf5;
  if (ext == ".wav") return Format::wav;
  if (ext == ".flac") return Format::flac;
  detail::raise<invalid_argument>(path.string(), ": unknown file extension '", ext,
                                  "' (give --format csv, npy, npz, mat, hdf5, wav or flac)");
}

Recording read_recording(const std::filesystem::path& path, const ReadOptions& o) {
  const Format format = format_of(path, o.format);
  switch (format) {
    case Format::npy: return Recording{read_npy_table(path, o.variables.empty() ? "" : o.variables.front()), std::nullopt, ""};
    case Format::npz: return Recording{read_npz_table(read_npz(path), path.string(), o), std::nullopt, ""};
    case Format::mat:
    case Format::hdf5:
    case Format::wav:
    case Format::flac: return backend_of(format, path.string()).read_file(path, o);
    default:
      return Recording{read_text(std::make_shared<const std::string>(read_file(path)), path.string(), o), std::nullopt, ""};
  }
}

Recording read_recording(std::span<const std::byte> bytes, const ReadOptions& o, std::string_view source) {
  const std::string where(source);
  const std::string_view text(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  switch (o.format) {
    case Format::automatic:
      detail::raise<invalid_argument>(where, ": reading bytes in memory needs the format (csv, npy, npz, mat, hdf5, wav "
                                      "or flac); there is no file extension to take it from");
    case Format::npy: {
      const NpyArray a = parse_npy(text, where);
      return Recording{table_from_npy(a, a.shape.size() == 1 && !o.variables.empty() ? o.variables.front() : "", where),
                       std::nullopt, ""};
    }
    case Format::npz: return Recording{read_npz_table(read_npz(bytes, where), where, o), std::nullopt, ""};
    case Format::mat:
    case Format::hdf5:
    case Format::wav:
    case Format::flac: return backend_of(o.format, where).read_bytes(bytes, where, o);
    default: return Recording{read_text(std::make_shared<const std::string>(text), where, o), std::nullopt, ""};
  }
}

Table read_table(const std::filesystem::path& path, const ReadOptions& options) {
  return read_recording(path, options).table;
}

void write_table(const std::filesystem::path& path, const Table& table, Format format) {
  const Format f = format_of(path, format);
  if (f == Format::npy) return write_npy(path, table);
  if (f == Format::csv) return write_csv(path, table);
  detail::raise<invalid_argument>(path.string(), ": phm writes tables as .csv or .npy, not ", to_string(f));
}

std::string resolve_column(const Table& table, std::string_view selector, std::string_view where) {
  if (table.has(selector)) return std::string(selector);
  // An HDF5 path selects its dataset; the columns carry the dataset's name only.
  const auto slash = selector.rfind('/');
  if (slash != std::string_view::npos && table.has(selector.substr(slash + 1))) return std::string(selector.substr(slash + 1));
  return pick(table.names(), selector, where, "column");
}

double rate_from_time_axis(const Eigen::Ref<const Vector>& t, std::string_view name, std::string_view where) {
  const Index n = t.size();
  if (n < 2) detail::raise<invalid_argument>(where, ": time column '", name, "' has fewer than 2 rows");
  std::vector<double> steps(static_cast<std::size_t>(n - 1));
  for (Index i = 0; i + 1 < n; ++i) steps[static_cast<std::size_t>(i)] = t[i + 1] - t[i];
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double median = sorted[sorted.size() / 2];
  if (!(median > 0.0) || !std::isfinite(median))
    detail::raise<invalid_argument>(where, ": time column '", name, "' does not increase (median step ", median, ")");
  // 1e-6 relative: the rounding of time stamps written with ~9 significant digits passes,
  // a missing sample (a step of 2) or a gap between snapshots does not.
  for (std::size_t i = 0; i < steps.size(); ++i)
    if (!(std::abs(steps[i] - median) <= 1e-6 * median))
      detail::raise<invalid_argument>(where, ": time column '", name, "' is not uniformly sampled: the step from data row ",
                                      i + 1, " to row ", i + 2, " is ", steps[i], " s but the median step is ", median,
                                      " s (give --fs and drop the time column, or split the recording)");
  // The mean step over the whole axis is the most accurate estimate once uniformity holds.
  return static_cast<double>(n - 1) / (t[n - 1] - t[0]);
}

StreamedTimeAxis::StreamedTimeAxis(const Eigen::Ref<const Vector>& lead, std::string name, std::string where)
    : name_(std::move(name)), where_(std::move(where)) {
  rate_ = rate_from_time_axis(lead, name_, where_);
  step_ = 1.0 / rate_;
}

void StreamedTimeAxis::check(const Eigen::Ref<const Vector>& t) {
  for (Index i = 0; i < t.size(); ++i, ++rows_) {
    if (rows_ > 0) {
      const double step = t[i] - last_;
      if (!(std::abs(step - step_) <= 1e-6 * step_))
        detail::raise<invalid_argument>(where_, ": time column '", name_, "' is not uniformly sampled: the step from data row ",
                                        rows_, " to row ", rows_ + 1, " is ", step, " s but the step of the first rows is ",
                                        step_, " s (give --fs and drop the time column, or split the recording)");
    }
    last_ = t[i];
  }
}

double sample_rate(const Recording& r, double given, std::string_view time_column, std::string_view where) {
  if (given != 0.0 && !(given > 0.0 && std::isfinite(given)))
    detail::raise<invalid_argument>(where, ": --fs must be a positive number of Hz, got ", given);
  if (given > 0.0) {
    if (r.sample_rate && std::abs(*r.sample_rate - given) > 1e-9 * given)
      detail::raise<invalid_argument>(where, ": --fs ", given, " disagrees with ", r.rate_origin, " (", *r.sample_rate,
                                      " Hz)");
    return given;
  }
  if (r.sample_rate) {
    if (!(*r.sample_rate > 0.0) || !std::isfinite(*r.sample_rate))
      detail::raise<invalid_argument>(where, ": ", r.rate_origin, " gives an invalid sampling rate ", *r.sample_rate);
    return *r.sample_rate;
  }
  if (!time_column.empty() && r.table.has(time_column))
    return rate_from_time_axis(r.table.column(time_column), time_column, where);
  detail::raise<invalid_argument>(where, ": the sampling rate is unknown: give --fs (the file has no rate and no time "
                                  "column '", time_column, "')");
}

}  // namespace phm::io