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
#include <optional>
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
  std::vector<std::string> features;  ///< --features: names (extract_named); empty: those of the FeatureSet
  std::vector<double> bearing;        ///< --bearing n,d,D[,angle]
  double shaft_hz = 0.0;
  int harmonics = 3;
  double half_width = 0.0;
  bool quiet = false;
  long chunk_rows = 65536;
  double resample = 0.0;  ///< --resample HZ (0: the recording's own rate)
  phm::cli::InputOptions input;
};

phm::features::Remainder parse_remainder(const std::string& s) {
  if (s == "drop") return phm::features::Remainder::drop;
  if (s == "keep") return phm::features::Remainder::keep;
  if (s == "reject") return phm::features::Remainder::reject;
  throw phm::invalid_argument("phm features: --remainder must be drop, keep or reject, got '" + s + "'");
}

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = s.find(',', start);
    out.push_back(s.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (out.back().empty()) throw phm::invalid_argument("phm features: --column has an empty name in '" + s + "'");
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

/// What is computed (features::extract_channels): the names of --features, else those of the
/// --extended or paper FeatureSet; the output columns; the spectral options.
struct Selection {
  std::vector<std::string> names;    ///< features per channel
  std::vector<std::string> columns;  ///< output columns (channel-prefixed with several channels)
  phm::features::SpectralOptions spectral;
};

Selection select_features(const FeaturesArgs& a, const phm::features::FeatureSet& set, double fs,
                          const std::vector<std::string>& channels) {
  using namespace phm;
  Selection s;
  // Always through extract_named(): its time-domain values are those of extract() bit for bit, and
  // its spectra are one planned FFT per window, so a window's values never depend on how windows
  // are batched (FFTW may vectorise a batch of transforms differently) — streamed output is then
  // the whole-file output.
  s.names = a.features.empty() ? set.names() : a.features;
  s.spectral.sampling_rate = fs;
  s.spectral.band_edges = a.extended ? set.band_edges : a.bands;
  s.spectral.harmonics = a.harmonics;
  s.spectral.half_width_hz = a.half_width;
  if (!a.bearing.empty()) {
    if (a.bearing.size() != 3 && a.bearing.size() != 4)
      throw invalid_argument("phm features: --bearing takes balls,ball_diameter,pitch_diameter[,contact_angle_deg], got " +
                             std::to_string(a.bearing.size()) + " numbers");
    if (a.bearing[0] != std::round(a.bearing[0]) || a.bearing[0] < 1 || a.bearing[0] > 1000)
      throw invalid_argument("phm features: --bearing: the ball count must be a whole number in 1..1000, got " +
                             io::format_number(a.bearing[0]));
    s.spectral.bearing = features::BearingGeometry{static_cast<int>(a.bearing[0]), a.bearing[1], a.bearing[2],
                                                   a.bearing.size() == 4 ? a.bearing[3] : 0.0};
    if (!(a.shaft_hz > 0.0)) throw invalid_argument("phm features: --bearing needs --shaft-hz (shaft speed [Hz])");
    s.spectral.shaft_hz = a.shaft_hz;
    s.spectral.validate("phm features: --bearing");
  } else if (a.shaft_hz > 0.0) {
    throw invalid_argument("phm features: --shaft-hz needs --bearing");
  }
  // Unknown names fail here, before any work, listing the known ones.
  const auto known = features::known_feature_names(s.spectral);
  for (const auto& n : s.names)
    if (std::find(known.begin(), known.end(), n) == known.end()) {
      std::string all;
      for (const auto& k : known) all += (all.empty() ? "" : ", ") + k;
      throw invalid_argument("phm features: --features: unknown feature '" + n + "'" +
                             (n.ends_with("_energy") ? " (bearing energies need --bearing and --shaft-hz)" : "") +
                             (n.starts_with("band_power_") ? " (band powers need --bands)" : "") +
                             "; the known features are: " + all);
    }
  for (const auto& ch : channels)
    for (const auto& n : s.names) s.columns.push_back(channels.size() > 1 ? ch + "_" + n : n);
  return s;
}

/// What run() and run_streamed() share once the rate is known: windows, feature set and selection.
struct Plan {
  phm::features::WindowOptions options;
  phm::features::FeatureSet set;
  Selection selection;
  double skip_samples = 0.0;
};

Plan make_plan(const FeaturesArgs& a, double fs, const std::vector<std::string>& channels) {
  using namespace phm;
  Plan p;
  p.options.length = a.window;
  p.options.hop = a.hop;
  p.options.remainder = parse_remainder(a.remainder);
  if (!std::isfinite(a.skip_seconds) || a.skip_seconds < 0.0)
    throw invalid_argument("phm features: --skip-seconds must be >= 0, got " + std::to_string(a.skip_seconds));
  p.skip_samples = std::round(a.skip_seconds * fs);  // compared as a double: 1e300 samples would overflow
  p.options.offset = a.offset + (p.skip_samples < 1e15 ? static_cast<Index>(p.skip_samples) : 0);
  p.options.validate("phm features");
  p.set = a.extended ? features::FeatureSet::extended(fs) : features::FeatureSet::paper();
  if (!a.bands.empty()) {
    if (!a.extended && a.features.empty()) throw invalid_argument("phm features: --bands needs --extended or --features");
    p.set.band_edges = a.bands;
    if (a.extended) p.set.validate("phm features: --bands");
  }
  p.selection = select_features(a, p.set, fs, channels);
  return p;
}

/**
 * The windows of one label run, fed chunk by chunk: full windows are computed as soon as their
 * samples are in, the samples before the next window start are dropped, so memory is bounded by
 * one chunk plus one window. Each window sees exactly the samples, hence the values, of the
 * whole-run computation (the features are per window); the tail policy is applied at the run's end.
 */
class RunWindows {
 public:
  RunWindows(const Plan& plan, const std::vector<std::string>& channels) : plan_(plan), channels_(channels) {}

  // Sums over a window are SIMD reductions whose rounding depends on the window's address parity
  // (2 doubles per packet): the buffer keeps global sample g at a position of g's parity, and a
  // computed segment starts at the run's parity, so every window sees the whole-file addresses.
  void start(std::string label, phm::Index begin) {
    label_ = std::move(label);
    run_begin_ = begin;
    buffer_begin_ = begin - (begin & 1);
    next_ = begin + plan_.options.offset;
    covered_end_ = begin;
    windows_ = 0;
    buffer_ = phm::Matrix::Zero(begin - buffer_begin_, static_cast<phm::Index>(channels_.size()));
    time_.assign(static_cast<std::size_t>(begin - buffer_begin_), 0.0);
  }
  /// Append rows [r0, r1) of the chunk's signals (and time).
  void append(const phm::Matrix& signals, const phm::Vector& time, phm::Index r0, phm::Index r1) {
    const phm::Index old = buffer_.rows();
    buffer_.conservativeResize(old + (r1 - r0), Eigen::NoChange);
    buffer_.bottomRows(r1 - r0) = signals.middleRows(r0, r1 - r0);
    if (time.size() > 0) time_.insert(time_.end(), time.data() + r0, time.data() + r1);
  }
  /// Compute the full windows now in the buffer; their rows go to `emit`.
  template <class Emit>
  void process(Emit&& emit) {
    const auto& o = plan_.options;
    const phm::Index end = buffer_begin_ + buffer_.rows();
    if (next_ < buffer_begin_ || next_ + o.length > end) return;
    const phm::Index n = (end - next_ - o.length) / o.hop + 1;
    phm::features::WindowOptions w = o;
    w.remainder = phm::features::Remainder::drop;
    emit(compute(next_, (n - 1) * o.hop + o.length, w), next_);
    windows_ += n;
    covered_end_ = next_ + (n - 1) * o.hop + o.length;
    next_ += n * o.hop;
    drop_before(std::min(next_, end) - 2);
  }
  /// The run ends at global sample `end`: the tail policy, or the whole-run error of a run without a full window.
  template <class Emit>
  void finish(phm::Index end, Emit&& emit) {
    const auto& o = plan_.options;
    if (windows_ == 0) {  // the buffer still holds the whole run: the whole-run rules and messages
      if (end > run_begin_) emit(whole_run(end - run_begin_), run_begin_);
      return;
    }
    const phm::Index left = end - std::max(next_, covered_end_);
    if (left <= 0 || o.remainder == phm::features::Remainder::drop) return;
    if (o.remainder == phm::features::Remainder::reject)
      throw phm::invalid_argument(with_label("phm::features::window_layout: the signal has " + std::to_string(end - run_begin_) +
                                             " samples; windows of " + std::to_string(o.length) + " with hop " +
                                             std::to_string(o.hop) + " from offset " + std::to_string(o.offset) +
                                             " leave " + std::to_string(left) + " samples over (Remainder::reject)"));
    const phm::Index len = end - next_;
    emit(compute(next_, len, {len, len, 0, phm::features::Remainder::drop}), next_);
  }
  [[nodiscard]] double time_at(phm::Index global) const {
    return time_[static_cast<std::size_t>(global - buffer_begin_)];
  }
  [[nodiscard]] const std::string& label() const noexcept { return label_; }

 private:
  /// Windows `w` (offset ignored) over the samples [first, first + length), global indices; the
  /// returned starts are relative to `first`.
  phm::features::FeatureMatrix compute(phm::Index first, phm::Index length, phm::features::WindowOptions w) const {
    const phm::Index shift = (first - run_begin_) & 1;  // start the segment at the run's parity
    w.offset = shift;
    auto fm = run_features(first - shift - buffer_begin_, length + shift, w);
    for (auto& st : fm.starts) st -= shift;
    return fm;
  }
  phm::features::FeatureMatrix whole_run(phm::Index length) const {
    return run_features(run_begin_ - buffer_begin_, length, plan_.options);
  }
  phm::features::FeatureMatrix run_features(phm::Index begin, phm::Index length, const phm::features::WindowOptions& w) const {
    const auto seg = buffer_.middleRows(begin, length);
    try {
      return phm::features::extract_channels(seg, channels_, w, plan_.selection.names, plan_.selection.spectral);
    } catch (const phm::invalid_argument& e) {
      throw phm::invalid_argument(with_label(e.what()));
    }
  }
  [[nodiscard]] std::string with_label(const std::string& m) const {
    return label_.empty() ? m : m + " (label '" + label_ + "')";
  }
  void drop_before(phm::Index global) {
    global -= global & 1;  // keep the parity (see start())
    const phm::Index k = global - buffer_begin_;
    if (k <= 0) return;
    const phm::Index rest = buffer_.rows() - k;
    buffer_.topRows(rest) = buffer_.bottomRows(rest).eval();
    buffer_.conservativeResize(rest, Eigen::NoChange);
    if (!time_.empty()) time_.erase(time_.begin(), time_.begin() + static_cast<std::ptrdiff_t>(k));
    buffer_begin_ = global;
  }

  const Plan& plan_;
  const std::vector<std::string>& channels_;
  std::string label_;
  phm::Index run_begin_ = 0, buffer_begin_ = 0, next_ = 0, covered_end_ = 0, windows_ = 0;
  phm::Matrix buffer_;
  std::vector<double> time_;
};

/// The output rows of windows `fm` whose first sample is `first`: label, window_start, time, features.
phm::io::Table window_rows(const FeaturesArgs& a, const Plan& plan, const RunWindows& run, bool has_time,
                           const phm::features::FeatureMatrix& fm, phm::Index first) {
  using namespace phm;
  io::Table out;
  const auto n = static_cast<std::size_t>(fm.rows());
  if (!a.label_column.empty()) out.add_column(a.label_column, std::vector<std::string>(n, run.label()));
  Vector starts(fm.rows()), times(fm.rows());
  for (Index k = 0; k < fm.rows(); ++k) {
    starts[k] = static_cast<double>(first + fm.starts[static_cast<std::size_t>(k)]);
    if (has_time) times[k] = run.time_at(first + fm.starts[static_cast<std::size_t>(k)]);
  }
  out.add_column("window_start", starts);
  if (has_time) out.add_column(a.time_column, times);
  out.add_columns(plan.selection.columns, fm.values);
  return out;
}

/// `phm features` in chunks (io::ChunkReader) when the rate is given by --fs: bounded memory,
/// the rows of the whole-file computation. Returns false (nothing done) where it does not apply.
bool run_streamed(const FeaturesArgs& a) {
  using namespace phm;
  if (a.chunk_rows == 0 || a.resample != 0.0 || a.sampling_rate < 0.0 || !std::isfinite(a.sampling_rate)) return false;
  const bool npy_out = io::format_of(a.out) == io::Format::npy;
  if (npy_out && !a.label_column.empty()) return false;  // a text column's .npy width is known at the end
  cli::reuse_freed_chunk_buffers();
  const cli::Stopwatch clock;
  const cli::Progress progress(a.quiet);
  const std::vector<std::string> selectors = split_list(a.column);
  io::ChunkReader reader(a.in, cli::input_read_options(a.in, a.input, selectors),
                         static_cast<std::size_t>(std::max(1L, a.chunk_rows)));
  if (!reader.streamed() || reader.sample_rate()) return false;
  // Without --fs, a uniform time column: its first rows give the rate, every chunk is checked.
  std::optional<io::StreamedTimeAxis> axis;
  if (!(a.sampling_rate > 0.0)) {
    io::ChunkReader lead(a.in, cli::input_read_options(a.in, a.input, selectors), io::StreamedTimeAxis::lead_rows);
    io::Table first;
    if (!lead.next(first) || !first.has(a.time_column) || !first.is_numeric(first.index(a.time_column))) return false;
    axis.emplace(first.column(a.time_column), a.time_column, "phm features");
  }
  io::Table chunk;
  if (!reader.next(chunk)) return false;
  std::vector<std::string> channels;
  for (const auto& sel : selectors) channels.push_back(io::resolve_column(chunk, sel, "phm features: --column"));
  if (!a.label_column.empty()) (void)chunk.index(a.label_column);
  const bool has_time = chunk.has(a.time_column);
  const double fs = axis ? axis->rate() : a.sampling_rate;
  const Plan plan = make_plan(a, fs, channels);
  RunWindows run(plan, channels);
  Index total = 0;
  bool started = false;
  io::write_file_streamed(a.out, [&](io::OutputStream& stream) {
    io::ChunkWriter writer(stream, io::format_of(a.out));
    const auto emit = [&](const features::FeatureMatrix& fm, Index first) {
      writer.write(window_rows(a, plan, run, has_time, fm, first));
    };
    do {
      const Matrix signals = chunk.matrix(channels);
      const Vector time = has_time ? chunk.column(a.time_column) : Vector();
      if (axis) axis->check(time);
      std::vector<std::string> labels;
      if (!a.label_column.empty()) labels = chunk.text(a.label_column);
      Index r0 = 0;
      while (r0 < signals.rows()) {
        Index r1 = signals.rows();
        if (!labels.empty()) {
          r1 = r0 + 1;
          while (r1 < signals.rows() && labels[static_cast<std::size_t>(r1)] == labels[static_cast<std::size_t>(r0)]) ++r1;
        }
        const std::string label = labels.empty() ? "" : labels[static_cast<std::size_t>(r0)];
        if (!started || label != run.label()) {
          if (started) run.finish(total + r0, emit);
          run.start(label, total + r0);
          started = true;
        }
        run.append(signals, time, r0, r1);
        run.process(emit);
        r0 = r1;
      }
      total += signals.rows();
      // No progress line per chunk: the total is unknown, and a refusal found at the end (a too long
      // --skip-seconds) must stay the only line on stderr.
    } while (reader.next(chunk));
    if (plan.skip_samples > static_cast<double>(total))
      throw invalid_argument("phm features: --skip-seconds " + io::format_number(a.skip_seconds) +
                             " is longer than the signal (" + std::to_string(total) + " samples at " +
                             io::format_number(fs) + " Hz)");
    run.finish(total, emit);
    writer.finish();
  });
  progress.stage_done("features", clock.seconds());
  return true;
}

void run(const FeaturesArgs& a) {
  using namespace phm;
  if (run_streamed(a)) return;
  const cli::Stopwatch clock;
  const cli::Progress progress(a.quiet);
  const std::vector<std::string> selectors = split_list(a.column);
  io::Recording recording = cli::read_input(a.in, a.input, selectors);
  const io::Table& table = recording.table;
  std::vector<std::string> channels;
  for (const auto& sel : selectors) channels.push_back(io::resolve_column(table, sel, "phm features: --column"));
  // --fs, else the file's own rate, else a uniform time column; never a silent default.
  double fs = io::sample_rate(recording, a.sampling_rate, a.time_column, "phm features");
  if (a.resample != 0.0) {
    if (!a.label_column.empty())
      throw invalid_argument("phm features: --resample cannot convert the labels of --label-column; resample each run");
    recording.table = cli::resample_input(table, channels, fs, a.resample, a.time_column, "phm features");
    fs = a.resample;
  }
  const Matrix signals = table.matrix(channels);
  const auto signal = signals.col(0);
  const bool has_time = table.has(a.time_column);

  const Plan plan = make_plan(a, fs, channels);
  if (plan.skip_samples > static_cast<double>(signal.size()))
    throw invalid_argument("phm features: --skip-seconds " + io::format_number(a.skip_seconds) + " is longer than the signal (" +
                           std::to_string(signal.size()) + " samples at " + io::format_number(fs) + " Hz)");
  const Selection& selection = plan.selection;

  // Runs of equal labels are separate signals: windows never straddle two modes, and the
  // offset (including --skip-seconds) applies from the start of every run.
  std::vector<std::string> labels;
  if (!a.label_column.empty()) labels = table.text(a.label_column);
  std::vector<LabelRun> runs = label_runs(labels);
  if (labels.empty()) runs.push_back({"", 0, signal.size(), 1});

  std::vector<std::string> out_labels;
  std::vector<double> starts;
  std::vector<double> times;
  Matrix values(0, static_cast<Index>(selection.columns.size()));
  const Vector time = has_time ? table.column(a.time_column) : Vector();
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const LabelRun& run = runs[r];
    features::FeatureMatrix fm;
    try {
      const Index n = run.end - run.begin;
      fm = features::extract_channels(signals.middleRows(run.begin, n), channels, plan.options, selection.names,
                                      selection.spectral);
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
  out.add_columns(selection.columns, values);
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
  cmd->add_option("--column", args->column,
                  "signal column, .mat variable or HDF5 dataset (name or suffix); several, comma-separated, give "
                  "channel-prefixed features <channel>_<feature>")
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
  cmd->add_option("--features", args->features,
                  "features by name, comma-separated, in this order (e.g. rms,kurtosis,spectral_centroid,"
                  "envelope_rms,bpfo_energy); an unknown name lists the known ones")
      ->delimiter(',');
  cmd->add_option("--bearing", args->bearing,
                  "bearing geometry for the ftf/bpfo/bpfi/bsf_energy features: balls,ball_diameter,pitch_diameter"
                  "[,contact_angle_deg]")
      ->delimiter(',');
  cmd->add_option("--shaft-hz", args->shaft_hz, "shaft speed [Hz] for the bearing energies")
      ->check(phm::cli::positive_number());
  cmd->add_option("--harmonics", args->harmonics, "bearing energies: harmonics h = 1..N of each frequency")
      ->capture_default_str();
  cmd->add_option("--half-width", args->half_width,
                  "bearing energies: half width of each band [Hz] (default 0: one bin, fs/window)");
  phm::cli::add_resample_option(cmd, args->resample);
  cmd->add_option("--chunk-rows", args->chunk_rows,
                  "rows read at a time when the input is streamed (.csv with a header or .npy, with --fs); 0: read "
                  "the whole input at once")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet", args->quiet, "no progress on stderr");
  cmd->callback([args] { run(*args); });
}

}  // namespace

PHM_CLI_COMMAND(features, 30, setup_features)
