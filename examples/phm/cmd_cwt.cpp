// `phm cwt`: continuous wavelet transform of one CSV column (phm::cwt, paper §6).
//
//   phm cwt --in sim.csv --column alpha --fs 1000 --wavelet morlet --norm l1 --voices 8
//           --fmin 2 --fmax 400 --out scalogram.csv [--magnitude | --power | --frames]
//
// Output layouts (docs/cwt.md):
//   --layout scales (default for --magnitude/--power): one row per scale; columns
//       frequency_hz, scale_s, fourier_period_s, then one column per sample named by its time [s].
//   --layout time: one row per sample; columns time_s, coi_hz, then one column per scale
//       named f<frequency in Hz>.
//   --frames: one row per window (the CWT–LSTM input); columns window_start_s, then
//       f<frequency in Hz>: the mean of log(1 + |W|) over the window (--window, --hop samples).
#include "command.hpp"
#include "input.hpp"

#include <phm/cwt.hpp>
#include <phm/io.hpp>

#include <charconv>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

namespace {

struct CwtArgs {
  std::string in;
  std::string column = "alpha";
  std::string out;
  double fs = 0.0;  // 0: the file's own rate, else a uniform time column "t"
  phm::cli::InputOptions input;
  std::string wavelet = "morlet";
  std::string norm = "l1";
  double voices = 8.0;
  double fmin = 2.0;
  double fmax = 400.0;
  std::string padding = "reflect";
  bool remove_mean = false;
  bool magnitude = false;
  bool power = false;
  bool frames = false;
  bool exact = false;
  bool single = false;
  std::string layout = "scales";
  phm::Index window = 100;
  phm::Index hop = 100;
  phm::Index threads = 1;
  bool quiet = false;
};

void append_number(std::string& out, double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  out.append(buffer, result.ptr);
}

std::string frequency_name(double f) {
  std::string name = "f";
  append_number(name, f);
  return name;
}

phm::cwt::Padding parse_padding(const std::string& text) {
  if (text == "reflect") return phm::cwt::Padding::reflect;
  if (text == "symmetric") return phm::cwt::Padding::symmetric;
  if (text == "zero") return phm::cwt::Padding::zero;
  if (text == "periodic") return phm::cwt::Padding::periodic;
  throw phm::invalid_argument("phm cwt: --padding must be reflect, symmetric, zero or periodic, got '" + text + "'");
}

/// |W| or |W|² of the signal in the chosen layout, as CSV text.
template <class Scalar>
std::string scalogram_csv(const phm::cwt::Cwt<Scalar>& cwt, const phm::Vector& x, const CwtArgs& a) {
  phm::MatrixX<Scalar> values = cwt.magnitude(x.cast<Scalar>());
  if (a.power) values = values.cwiseAbs2();
  const phm::Index n = values.rows();
  const phm::Index scales = values.cols();
  const phm::Vector& freq = cwt.frequencies();
  std::string csv;
  csv.reserve(static_cast<std::size_t>(n * scales) * 24 + 1024);
  if (a.layout == "scales") {
    csv += "frequency_hz,scale_s,fourier_period_s";
    for (phm::Index i = 0; i < n; ++i) {
      csv += ',';
      append_number(csv, static_cast<double>(i) / a.fs);
    }
    csv += '\n';
    const phm::Vector periods = cwt.fourier_periods();
    for (phm::Index j = 0; j < scales; ++j) {
      append_number(csv, freq[j]);
      csv += ',';
      append_number(csv, cwt.scales()[j]);
      csv += ',';
      append_number(csv, periods[j]);
      for (phm::Index i = 0; i < n; ++i) {
        csv += ',';
        append_number(csv, static_cast<double>(values(i, j)));
      }
      csv += '\n';
    }
  } else {
    csv += "time_s,coi_hz";
    for (phm::Index j = 0; j < scales; ++j) csv += ',' + frequency_name(freq[j]);
    csv += '\n';
    const auto& wavelet = cwt.options().wavelet;
    for (phm::Index i = 0; i < n; ++i) {
      append_number(csv, static_cast<double>(i) / a.fs);
      csv += ',';
      const double coi = cwt.coi()[i];
      // The COI as the lowest reliable frequency; "inf" at the two edge samples.
      if (coi == 0.0) csv += "inf";
      else append_number(csv, std::isinf(coi) ? 0.0 : phm::cwt::scale_to_frequency(wavelet, coi));
      for (phm::Index j = 0; j < scales; ++j) {
        csv += ',';
        append_number(csv, static_cast<double>(values(i, j)));
      }
      csv += '\n';
    }
  }
  return csv;
}

template <class Scalar>
std::string frames_csv(const phm::cwt::Cwt<Scalar>& cwt, const phm::Vector& x, const CwtArgs& a) {
  const auto frames = cwt.frames(x.cast<Scalar>(), {a.window, a.hop, !a.exact});
  std::string csv = "window_start_s";
  for (phm::Index j = 0; j < frames.frequencies.size(); ++j) csv += ',' + frequency_name(frames.frequencies[j]);
  csv += '\n';
  for (phm::Index w = 0; w < frames.values.rows(); ++w) {
    append_number(csv, static_cast<double>(frames.window_start[w]) / a.fs);
    for (phm::Index j = 0; j < frames.values.cols(); ++j) {
      csv += ',';
      append_number(csv, static_cast<double>(frames.values(w, j)));
    }
    csv += '\n';
  }
  return csv;
}

template <class Scalar>
std::string run(const phm::Vector& x, const CwtArgs& a) {
  phm::cwt::CwtOptions options;
  options.sampling_rate = a.fs;
  options.wavelet = phm::cwt::Wavelet::parse(a.wavelet);
  if (a.norm == "l1") options.normalization = phm::cwt::Normalization::l1;
  else if (a.norm == "l2") options.normalization = phm::cwt::Normalization::l2;
  else throw phm::invalid_argument("phm cwt: --norm must be l1 or l2, got '" + a.norm + "'");
  options.padding = parse_padding(a.padding);
  options.remove_mean = a.remove_mean;
  options.threads = a.threads;
  if (!a.frames) {  // before any allocation: the coefficients and their CSV text
    const double scales = static_cast<double>(
        phm::cwt::scales_from_frequency_range(options.wavelet, a.fmin, a.fmax, a.voices, a.fs).size());
    phm::check_memory(static_cast<double>(x.size()) * scales * (3.0 * sizeof(Scalar) + 24.0),
                      "the scalogram of " + std::to_string(x.size()) + " samples x " + phm::io::format_number(scales) + " scales",
                      "use --frames, fewer --voices, a narrower --fmin..--fmax or a shorter signal");
  }
  const auto cwt = phm::cwt::Cwt<Scalar>::from_frequency_range(x.size(), a.fmin, a.fmax, a.voices, options);
  return a.frames ? frames_csv(cwt, x, a) : scalogram_csv(cwt, x, a);
}

void setup_cwt(CLI::App& app) {
  auto args = std::make_shared<CwtArgs>();
  auto* cmd = app.add_subcommand("cwt", "Continuous wavelet transform (scalogram or CWT-LSTM frames) of a CSV column");
  cmd->add_option("--in", args->in, "input recording (.csv, .npy, .npz, .mat, .h5, .wav, .flac)")->required();
  cmd->add_option("--column", args->column, "column, .mat variable or HDF5 dataset to transform (name or suffix)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "output CSV")->required();
  cmd->add_option("--fs", args->fs, "sampling rate [Hz]; default: the file's own rate, else a uniform time column t");
  phm::cli::add_input_options(cmd, args->input);
  cmd->add_option("--wavelet", args->wavelet, "morlet[:w0], morse[:gamma,beta], paul[:m], dog[:m], mexh")
      ->capture_default_str();
  cmd->add_option("--norm", args->norm, "l1 (|W| = amplitude of a tone) or l2 (Torrence & Compo)")
      ->capture_default_str();
  cmd->add_option("--voices", args->voices, "voices per octave")->capture_default_str();
  cmd->add_option("--fmin", args->fmin, "lowest frequency [Hz]")->capture_default_str();
  cmd->add_option("--fmax", args->fmax, "highest frequency [Hz] (at most fs/2)")->capture_default_str();
  cmd->add_option("--padding", args->padding, "reflect, symmetric, zero or periodic")->capture_default_str();
  cmd->add_flag("--remove-mean", args->remove_mean, "subtract the mean before the transform");
  auto* magnitude = cmd->add_flag("--magnitude", args->magnitude, "write |W| (the default)");
  auto* power = cmd->add_flag("--power", args->power, "write |W|^2");
  auto* frames = cmd->add_flag("--frames", args->frames, "write per-window means of log(1+|W|) (CWT-LSTM frames)");
  magnitude->excludes(power)->excludes(frames);
  power->excludes(frames);
  cmd->add_option("--window", args->window, "frames: window length [samples]")->capture_default_str();
  cmd->add_option("--hop", args->hop, "frames: hop between windows [samples]")->capture_default_str();
  cmd->add_flag("--exact", args->exact, "frames: full-resolution path instead of the multi-rate one");
  cmd->add_option("--layout", args->layout, "scales (row per scale) or time (row per sample)")->capture_default_str();
  cmd->add_flag("--float", args->single, "compute in single precision");
  cmd->add_option("--threads", args->threads, "threads over scales (0 = all cores)")->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "no progress on stderr");
  cmd->callback([args] {
    CwtArgs& a = *args;
    if (a.layout != "scales" && a.layout != "time")
      throw phm::invalid_argument("phm cwt: --layout must be scales or time, got '" + a.layout + "'");
    const phm::cli::Progress progress(a.quiet);
    phm::cli::Stopwatch clock;
    const phm::io::Recording recording = phm::cli::read_input(a.in, a.input, {a.column});
    const phm::Vector x = recording.table.column(phm::io::resolve_column(recording.table, a.column, "phm cwt: --column"));
    a.fs = phm::io::sample_rate(recording, a.fs, "t", "phm cwt");
    PHM_CHECK(x.size() >= 1, "phm cwt", "column '", a.column, "' of ", a.in, " is empty");
    progress.stage_done("read " + std::to_string(x.size()) + " samples", clock.seconds());
    phm::cli::Stopwatch transform_clock;
    const std::string csv = a.single ? run<float>(x, a) : run<double>(x, a);
    progress.stage_done("cwt", transform_clock.seconds());
    phm::io::write_file_atomic(a.out, csv);
    progress.stage_done("wrote " + a.out, clock.seconds());
  });
}

}  // namespace

PHM_CLI_COMMAND(cwt, 60, setup_cwt)
