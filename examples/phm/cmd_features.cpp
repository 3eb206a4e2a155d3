// `phm features`: fixed-window features of one signal column of a CSV file (paper §4).
//
//   phm features --in sim.csv --column alpha --window 100 --hop 100 --out features.csv
//   phm features --in sim.csv --column alpha --label-column mode --skip-seconds 1 --extended --out f.csv
#include "command.hpp"
#include "input.hpp"

#include <phm/features.hpp>
#include <phm/io.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace {

struct FeaturesArgs {
  std::string in;
  std::string out;
  std::string column = "alpha";
  std::string time_column = "t";
  std::string label_column;
  double sampling_rate = 0.0;
  long window = 100;
  long hop = 100;
  long offset = 0;
  double skip_seconds = 0.0;
  std::string remainder = "drop";
  bool extended = false;
  std::vector<double> bands;
  bool quiet = false;
  phm::cli::InputOptions input;
};

phm::features::Remainder parse_remainder(const std::string& s) {
  if (s == "drop") return phm::features::Remainder::drop;
  if (s == "keep") return phm::features::Remainder::keep;
  if (s == "reject") return phm::features::Remainder::reject;
  throw phm::invalid_argument("phm features: --remainder must be drop, keep or reject, got '" + s + "'");
}

void run(const FeaturesArgs& a) {
  using namespace phm;
  const cli::Stopwatch clock;
  const cli::Progress progress(a.quiet);
  const io::Recording recording = cli::read_input(a.in, a.input, {a.column});
  const io::Table& table = recording.table;
  const Vector signal = table.column(io::resolve_column(table, a.column, "phm features: --column"));

  // --fs, else the file's own rate, else a uniform time column; never a silent default.
  const bool has_time = table.has(a.time_column);
  const double fs = io::sample_rate(recording, a.sampling_rate, a.time_column, "phm features");

  features::WindowOptions options;
  options.length = a.window;
  options.hop = a.hop;
  options.remainder = parse_remainder(a.remainder);
  if (!std::isfinite(a.skip_seconds) || a.skip_seconds < 0.0)
    throw invalid_argument("phm features: --skip-seconds must be >= 0, got " + std::to_string(a.skip_seconds));
  // Compared as doubles first: llround of 1e300 samples would overflow.
  const double skip_samples = std::round(a.skip_seconds * fs);
  if (skip_samples > static_cast<double>(signal.size()))
    throw invalid_argument("phm features: --skip-seconds " + io::format_number(a.skip_seconds) + " is longer than the signal (" +
                           std::to_string(signal.size()) + " samples at " + io::format_number(fs) + " Hz)");
  options.offset = a.offset + static_cast<Index>(skip_samples);
  options.validate("phm features");
  features::FeatureSet set = a.extended ? features::FeatureSet::extended(fs) : features::FeatureSet::paper();
  if (!a.bands.empty()) {
    if (!a.extended) throw invalid_argument("phm features: --bands needs --extended");
    set.band_edges = a.bands;
    set.validate("phm features: --bands");
  }

  // Runs of equal labels are separate signals: windows never straddle two modes, and the
  // offset (including --skip-seconds) applies from the start of every run.
  std::vector<std::string> labels;
  if (!a.label_column.empty()) labels = table.text(a.label_column);
  std::vector<LabelRun> runs = label_runs(labels);
  if (labels.empty()) runs.push_back({"", 0, signal.size(), 1});

  std::vector<std::string> out_labels;
  std::vector<double> starts;
  std::vector<double> times;
  Matrix values(0, set.size());
  const Vector time = has_time ? table.column(a.time_column) : Vector();
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const LabelRun& run = runs[r];
    features::FeatureMatrix fm;
    try {
      fm = features::extract(signal.segment(run.begin, run.end - run.begin), options, set);
    } catch (const invalid_argument& e) {
      throw invalid_argument(std::string(e.what()) +
                             (labels.empty() ? "" : " (label '" + labels[static_cast<std::size_t>(run.begin)] + "')"));
    }
    const Index old = values.rows();
    values.conservativeResize(old + fm.rows(), Eigen::NoChange);
    values.bottomRows(fm.rows()) = fm.values;
    for (const Index s : fm.starts) {
      starts.push_back(static_cast<double>(run.begin + s));
      if (has_time) times.push_back(time[run.begin + s]);
      if (!labels.empty()) out_labels.push_back(labels[static_cast<std::size_t>(run.begin)]);
    }
    progress("features", r + 1, runs.size());
  }

  io::Table out;
  if (!labels.empty()) out.add_column(a.label_column, out_labels);
  out.add_column("window_start", Eigen::Map<const Vector>(starts.data(), static_cast<Index>(starts.size())));
  if (has_time) out.add_column(a.time_column, Eigen::Map<const Vector>(times.data(), static_cast<Index>(times.size())));
  out.add_columns(set.names(), values);
  io::write_table(a.out, out);
  progress.stage_done("features", clock.seconds());
}

void setup_features(CLI::App& app) {
  auto args = std::make_shared<FeaturesArgs>();
  auto* cmd = app.add_subcommand("features",
                                 "Time-domain features of fixed windows of one signal column (paper §4).\n"
                                 "Writes one row per window: [label], window_start (sample index), [time], then the "
                                 "features (mean, rms, std, var, peak_to_peak, max, min, crest_factor [, extended]).");
  cmd->add_option("--in", args->in, "input recording (.csv, .npy, .npz, .mat, .h5, .wav, .flac)")->required();
  cmd->add_option("--out", args->out, "output table, .csv or .npy (written atomically)")->required();
  cmd->add_option("--column", args->column, "signal column, .mat variable or HDF5 dataset (name or suffix)")
      ->capture_default_str();
  phm::cli::add_input_options(cmd, args->input);
  cmd->add_option("--window", args->window, "window length [samples]")->capture_default_str();
  cmd->add_option("--hop", args->hop, "hop between window starts [samples]")->capture_default_str();
  cmd->add_option("--offset", args->offset, "first sample of the first window [samples]")->capture_default_str();
  cmd->add_option("--skip-seconds", args->skip_seconds,
                  "drop this start-up transient [s] before windowing (reference scenario: 1)")
      ->capture_default_str();
  cmd->add_option("--time-column", args->time_column,
                  "time column [s]: gives the sampling rate and is passed through if present")
      ->capture_default_str();
  cmd->add_option("--fs,--sampling-rate", args->sampling_rate,
                  "sampling rate [Hz]; default: the file's own rate (WAV, HDF5 sample_rate), else a uniform time "
                  "column; else an error")
      ->check(phm::cli::positive_number());
  cmd->add_option("--label-column", args->label_column,
                  "mode/label column passed through; each run of equal labels is windowed separately");
  cmd->add_option("--remainder", args->remainder, "tail shorter than a window: drop, keep or reject")
      ->capture_default_str();
  cmd->add_flag("--extended", args->extended,
                "add skewness, kurtosis, shape/impulse/clearance factors, spectral centroid and band powers");
  cmd->add_option("--bands", args->bands, "with --extended: band edges [Hz], increasing, e.g. 0,1000,3000,6000")
      ->delimiter(',');
  cmd->add_flag("--quiet", args->quiet, "no progress on stderr");
  cmd->callback([args] { run(*args); });
}

}  // namespace

PHM_CLI_COMMAND(features, 30, setup_features)
