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

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <cmath>
#include <functional>
#include <map>
#include <optional>
#include <limits>
#include <memory>
#include <numeric>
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
  long chunk_rows = 65536;
  double resample = 0.0;  // --resample HZ (0: the recording's own rate)
  phm::Index block_windows = 0;  // 0: chosen from the padding (StreamedFrames)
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

phm::cwt::CwtOptions transform_options(const CwtArgs& a) {
  phm::cwt::CwtOptions options;
  options.sampling_rate = a.fs;
  options.wavelet = phm::cwt::Wavelet::parse(a.wavelet);
  if (a.norm == "l1") options.normalization = phm::cwt::Normalization::l1;
  else if (a.norm == "l2") options.normalization = phm::cwt::Normalization::l2;
  else throw phm::invalid_argument("phm cwt: --norm must be l1 or l2, got '" + a.norm + "'");
  options.padding = parse_padding(a.padding);
  options.remove_mean = a.remove_mean;
  options.threads = a.threads;
  return options;
}

/**
 * Frames of a signal that arrives in pieces (overlap-save over blocks of windows), so that the
 * memory is one block whatever the signal length. Block b holds the windows [w0, w0 + B); its
 * transform is taken over the samples [g, g + T) clipped to the signal, where g is w0·hop − p (p:
 * the transform's own edge padding, CwtOptions::pad_efolding_times e-folding times of the largest
 * scale) rounded down to a multiple of G = lcm(hop, D) and T = (B − 1)·hop + L + m + p + G (m: p
 * rounded up to whole hops) is the same for every block but the last. So the windows stay on the
 * whole-file grid, every kernel sees real samples (not a reflection) at least as far as the
 * whole-file transform pads, and on the multi-rate path every block evaluates each scale at the
 * same factor and on the same decimated sample grid as the whole-file transform: D is the largest
 * multirate_decimation() of the scales and every FFT length a multiple of it. What remains is what
 * lies beyond the margin (docs/io.md, "Streaming", gives the bound and the measured difference).
 * Blocks depend only on sample positions, never on how the input was chunked, so any --chunk-rows
 * gives the same bytes; a signal shorter than one block is one whole-file transform.
 */
template <class Scalar>
class StreamedFrames {
 public:
  using Sink = std::function<void(const phm::cwt::Frames<Scalar>&, phm::Index first, phm::Index count, phm::Index offset)>;
  StreamedFrames(const CwtArgs& a, Sink sink) : a_(a), options_(transform_options(a)), sink_(std::move(sink)) {
    PHM_CHECK(a.window >= 1 && a.hop >= 1, "phm cwt", "--window and --hop must be >= 1, got ", a.window, " and ", a.hop);
    scales_ = phm::cwt::scales_from_frequency_range(options_.wavelet, a.fmin, a.fmax, a.voices, a.fs);
    phm::Index decimation = 1;
    if (!a.exact)
      for (phm::Index j = 0; j < scales_.size(); ++j)
        decimation = std::max(decimation, phm::cwt::multirate_decimation(scales_[j], options_));
    options_.fft_length_multiple = decimation;
    align_ = std::lcm(a.hop, decimation);
    const phm::cwt::Cwt<Scalar> probe(std::max<phm::Index>(a.window, 8), scales_, options_);
    pad_ = probe.pad_left();
    margin_ = (pad_ + a.hop - 1) / a.hop * a.hop;
    const phm::Index fixed = a.window + margin_ + pad_ + align_;  // span = (block - 1)·hop + fixed
    if (a.block_windows > 0) {
      block_ = a.block_windows;
    } else {
      // At least 32 margins or 65536 samples, then as many windows as fit the power-of-two FFT
      // length at or above that block's (FFTW's fastest lengths, bench/cwt.cpp "inverse_fft"), with
      // room for the last block's alignment slack (finish()) so that it shares the FFT length.
      const phm::Index least = std::max<phm::Index>(1, (std::max<phm::Index>(32 * margin_, 65536) + a.hop - 1) / a.hop);
      // (the transform pads p = pad_ on each side; a power of two is an efficient FFT length)
      const auto fft = static_cast<phm::Index>(
          std::bit_ceil(static_cast<std::uint64_t>((least - 1) * a.hop + fixed + align_ + 2 * pad_)));
      block_ = std::max(least, (fft - 2 * pad_ - fixed - align_) / a.hop + 1);
    }
    span_ = (block_ - 1) * a.hop + fixed;
  }
  /// Append samples; transforms every block whose samples are all there.
  void push(const phm::Vector& x) {
    buffer_.insert(buffer_.end(), x.data(), x.data() + x.size());
    while (true) {
      const phm::Index begin = segment_begin(), end = begin + span_;
      if (start_ + static_cast<phm::Index>(buffer_.size()) < end) return;
      transform(begin, end, block_);
    }
  }
  /// The last windows, once the signal length is known. @throws when the signal is shorter than a window.
  void finish() {
    const phm::Index n = start_ + static_cast<phm::Index>(buffer_.size());
    PHM_CHECK(n >= a_.window, "phm cwt", "--frames needs at least --window = ", a_.window, " samples, the signal has ", n);
    const phm::Index windows = (n - a_.window) / a_.hop + 1;
    if (next_ >= windows) return;
    // The last block starts early enough to be a whole block long (the samples kept in push()
    // allow it), so it reuses the interior blocks' FFT length, filters and plans instead of
    // building its own: the windows it recomputes cost less than a new filter bank.
    const phm::Index begin = n >= span_ ? std::min(segment_begin(), (n - span_) / align_ * align_) : segment_begin();
    transform(begin, n, windows - next_);
  }
  [[nodiscard]] const phm::Vector& frequencies() const noexcept { return frequencies_; }

 private:
  phm::Index segment_begin() const {
    const phm::Index want = next_ * a_.hop - pad_;
    return want <= 0 ? 0 : want / align_ * align_;
  }
  void transform(phm::Index begin, phm::Index end, phm::Index count) {
    const phm::Index length = end - begin;
    auto it = plans_.find(length);
    if (it == plans_.end()) {
      // A new length shares the filters and plans of the previous block's transform when their FFT
      // lengths agree (Cwt::for_length).
      auto made = plans_.empty() ? phm::cwt::Cwt<Scalar>(length, scales_, options_) : last_->for_length(length);
      if (plans_.size() > 3) plans_.clear();  // first, interior and last lengths; a stale one is rebuilt
      it = plans_.emplace(length, std::move(made)).first;
    }
    last_ = &it->second;
    const phm::VectorX<Scalar> x =
        Eigen::Map<const phm::Vector>(buffer_.data() + (begin - start_), length).template cast<Scalar>();
    const auto frames = it->second.frames(x, {a_.window, a_.hop, !a_.exact});
    frequencies_ = frames.frequencies;
    sink_(frames, (next_ * a_.hop - begin) / a_.hop, count, begin);
    next_ += count;
    // Samples before the next segment are done with, except the last span_ of them (rounded to
    // the block alignment), which finish() may start the last block from.
    const phm::Index end_of_buffer = start_ + static_cast<phm::Index>(buffer_.size());
    const phm::Index keep_from =
        std::min(segment_begin(), std::max<phm::Index>(start_, (end_of_buffer - span_) / align_ * align_));
    buffer_.erase(buffer_.begin(), buffer_.begin() + (keep_from - start_));
    start_ = keep_from;
  }

  const CwtArgs& a_;
  phm::cwt::CwtOptions options_;
  Sink sink_;
  phm::Vector scales_, frequencies_;
  phm::Index pad_ = 0, align_ = 1, margin_ = 0, block_ = 0, span_ = 0, next_ = 0, start_ = 0;
  std::vector<double> buffer_;  // samples [start_, start_ + size)
  std::map<phm::Index, phm::cwt::Cwt<Scalar>> plans_;
  const phm::cwt::Cwt<Scalar>* last_ = nullptr;  // the transform of the previous block (in plans_)
};

/// The frame rows [first, first + count) of a block as a table: window_start_s, then f<frequency>.
template <class Scalar>
phm::io::Table frames_table(const phm::cwt::Frames<Scalar>& frames, phm::Index first, phm::Index count,
                            phm::Index offset, double fs) {
  phm::io::Table t;
  phm::Vector start(count);
  for (phm::Index w = 0; w < count; ++w) start[w] = static_cast<double>(frames.window_start[first + w] + offset) / fs;
  t.add_column("window_start_s", start);
  for (phm::Index j = 0; j < frames.values.cols(); ++j)
    t.add_column(frequency_name(frames.frequencies[j]), frames.values.col(j).segment(first, count).template cast<double>());
  return t;
}

/// The sampling rate for a streamed input: --fs, else the file's own rate (whole-file formats),
/// else the first rows of the time column "t" (io::StreamedTimeAxis, checked chunk by chunk).
std::optional<phm::io::StreamedTimeAxis> streamed_rate(CwtArgs& a, const phm::io::ReadOptions& read) {
  phm::io::ChunkReader lead(a.in, read, phm::io::StreamedTimeAxis::lead_rows);
  phm::io::Table first;
  const bool any = lead.next(first);
  phm::io::Recording r;
  r.sample_rate = lead.sample_rate();
  r.rate_origin = "the file";
  if (a.fs > 0.0 || r.sample_rate || !any || !first.has("t")) {
    a.fs = phm::io::sample_rate(r, a.fs, "t", "phm cwt");
    return std::nullopt;
  }
  phm::io::StreamedTimeAxis axis(first.column("t"), "t", "phm cwt");
  a.fs = axis.rate();
  return axis;
}

/// The whole input column (the rate: --fs, the file's, or a uniform time column t), converted to
/// --resample HZ when given (then a.fs is that rate).
phm::Vector whole_signal(CwtArgs& a) {
  const phm::io::Recording recording = phm::cli::read_input(a.in, a.input, {a.column});
  const std::string column = phm::io::resolve_column(recording.table, a.column, "phm cwt: --column");
  a.fs = phm::io::sample_rate(recording, a.fs, "t", "phm cwt");
  if (a.resample == 0.0) return recording.table.column(column);
  const phm::io::Table r = phm::cli::resample_input(recording.table, {column}, a.fs, a.resample, "t", "phm cwt");
  a.fs = a.resample;
  return r.column(column);
}

/// The heap's next `bytes` on transparent huge pages (Linux THP in "madvise" mode): a block is
/// reserved, advised and freed at once, so that the malloc heap (kept, not trimmed, by
/// reuse_freed_chunk_buffers) hands it out later and its first touch costs one fault per 2 MiB
/// instead of one per 4 KiB. The streamed transform's buffers (input chunks, blocks, frames) are
/// short-lived megabytes; page faults were half the CPU time of `phm cwt --frames` on the
/// development machine (docs/cwt.md, "Performance"). Memory is only used where touched.
void heap_on_huge_pages(std::size_t bytes) {
#if defined(__GLIBC__) && defined(MADV_HUGEPAGE)
  constexpr std::size_t huge = std::size_t{2} << 20;
  void* block = std::malloc(bytes + huge);
  if (block == nullptr) return;
  const auto start = (reinterpret_cast<std::uintptr_t>(block) + huge - 1) / huge * huge;
  ::madvise(reinterpret_cast<void*>(start), bytes / huge * huge, MADV_HUGEPAGE);
  std::free(block);
#else
  (void)bytes;
#endif
}

/// --frames: the input read in chunks (--chunk-rows), the frames written block by block (.csv or .npy).
template <class Scalar>
void streamed_frames(CwtArgs& a, const phm::cli::Progress& progress) {
  phm::cli::reuse_freed_chunk_buffers();
  heap_on_huge_pages(std::size_t{64} << 20);
  if (a.resample != 0.0) {  // libsamplerate is given the whole signal
    const phm::Vector x = whole_signal(a);
    phm::io::write_file_streamed(a.out, [&](phm::io::OutputStream& stream) {
      phm::io::ChunkWriter writer(stream, phm::io::format_of(a.out));
      StreamedFrames<Scalar> frames(a, [&](const auto& f, phm::Index first, phm::Index count, phm::Index offset) {
        writer.write(frames_table(f, first, count, offset, a.fs));
      });
      frames.push(x);
      frames.finish();
      writer.finish();
    });
    return;
  }
  const phm::io::ReadOptions read = phm::cli::input_read_options(a.in, a.input, {a.column});
  auto axis = streamed_rate(a, read);
  phm::io::ChunkReader reader(a.in, read, static_cast<std::size_t>(a.chunk_rows));
  const phm::cli::Stopwatch clock;
  phm::io::write_file_streamed(a.out, [&](phm::io::OutputStream& stream) {
    phm::io::ChunkWriter writer(stream, phm::io::format_of(a.out));
    StreamedFrames<Scalar> frames(a, [&](const auto& f, phm::Index first, phm::Index count, phm::Index offset) {
      writer.write(frames_table(f, first, count, offset, a.fs));
    });
    phm::io::Table chunk;
    std::string column;
    while (reader.next(chunk)) {
      if (column.empty()) column = phm::io::resolve_column(chunk, a.column, "phm cwt: --column");
      if (axis) axis->check(chunk.column("t"));
      frames.push(chunk.column(column));
    }
    if (column.empty()) throw phm::invalid_argument("phm cwt: " + a.in + " has no rows");
    frames.finish();
    std::vector<std::string> names{"window_start_s"};
    for (phm::Index j = 0; j < frames.frequencies().size(); ++j) names.push_back(frequency_name(frames.frequencies()[j]));
    writer.finish(names);
  });
  progress.stage_done("cwt frames of " + std::to_string(reader.rows_read()) + " samples", clock.seconds());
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
std::string run(const phm::Vector& x, const CwtArgs& a) {
  const phm::cwt::CwtOptions options = transform_options(a);
  // before any allocation: the coefficients and their CSV text
  const double scales = static_cast<double>(
      phm::cwt::scales_from_frequency_range(options.wavelet, a.fmin, a.fmax, a.voices, a.fs).size());
  phm::check_memory(static_cast<double>(x.size()) * scales * (3.0 * sizeof(Scalar) + 24.0),
                    "the scalogram of " + std::to_string(x.size()) + " samples x " + phm::io::format_number(scales) + " scales",
                    "use --frames, fewer --voices, a narrower --fmin..--fmax or a shorter signal");
  const auto cwt = phm::cwt::Cwt<Scalar>::from_frequency_range(x.size(), a.fmin, a.fmax, a.voices, options);
  return scalogram_csv(cwt, x, a);
}

void setup_cwt(CLI::App& app) {
  auto args = std::make_shared<CwtArgs>();
  auto* cmd = app.add_subcommand("cwt", "Continuous wavelet transform (scalogram or CWT-LSTM frames) of a CSV column");
  cmd->add_option("--in", args->in, "input recording (.csv, .npy, .npz, .mat, .h5, .wav, .flac)")->required();
  cmd->add_option("--column", args->column, "column, .mat variable or HDF5 dataset to transform (name or suffix)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "output .csv (--frames: .csv or .npy, written as it is computed)")->required();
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
  cmd->add_option("--layout", args->layout, "scales (row per scale) or time (row per sample); not with --frames "
                                           "(always a row per window)")
      ->capture_default_str()
      ->excludes(frames);
  cmd->add_flag("--float", args->single, "compute in single precision");
  cmd->add_option("--threads", args->threads, "threads over scales (0 = all cores)")->capture_default_str();
  phm::cli::add_resample_option(cmd, args->resample);
  cmd->add_option("--chunk-rows", args->chunk_rows, "frames: input rows read at a time (0 = the whole file)")
      ->capture_default_str();
  cmd->add_option("--block-windows", args->block_windows,
                  "frames: windows per transformed block (0 = 32 edge paddings or 65536 samples, whichever is more)")
      ->capture_default_str();
  cmd->add_flag("--quiet", args->quiet, "no progress on stderr");
  cmd->callback([args] {
    CwtArgs& a = *args;
    if (a.layout != "scales" && a.layout != "time")
      throw phm::invalid_argument("phm cwt: --layout must be scales or time, got '" + a.layout + "'");
    const phm::cli::Progress progress(a.quiet);
    if (a.chunk_rows < 0) throw phm::invalid_argument("phm cwt: --chunk-rows must be >= 0, got " + std::to_string(a.chunk_rows));
    if (a.frames && a.remove_mean) throw phm::invalid_argument("phm cwt: --remove-mean needs the whole signal's mean; it is not available with --frames");
    if (a.frames) {
      if (a.padding == "periodic") throw phm::invalid_argument("phm cwt: --padding periodic wraps the whole signal; it is not available with --frames");
      if (a.chunk_rows == 0) a.chunk_rows = std::numeric_limits<long>::max() / 2;  // 0: the whole file in one chunk
      if (a.single) streamed_frames<float>(a, progress);
      else streamed_frames<double>(a, progress);
      return;
    }
    if (const auto f = phm::io::format_of(a.out); f != phm::io::Format::csv)
      throw phm::invalid_argument(a.out + ": the scalogram is written as .csv (only --frames writes .npy too)");
    phm::cli::Stopwatch clock;
    const phm::Vector x = whole_signal(a);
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
