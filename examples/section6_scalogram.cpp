// Paper §6, input side of the CWT–LSTM: scalograms of the load acceleration α(t) for the
// healthy (Mode 0) and the most severe (Mode 9) condition, and the per-window frames the
// LSTM consumes.
//
//   build/examples/section6_scalogram [output_dir]                 (default: section6_output)
//   build/examples/section6_scalogram output_dir signal.csv column  (your own signal; fs 1 kHz)
//
// reference scenario configuration: CWT over each mode's whole kept signal (19 s at 1 kHz), analytic Morlet
// ω0 = 6, L1 normalization (a tone of amplitude A has |W| = A), 8 voices per octave from 2 to
// 400 Hz; frames = mean of log(1 + |W|) over 100-sample windows (multi-rate path).
// Writes <dir>/section6_frames_<name>.csv (one row per window, one column per frequency) and
// <dir>/section6_scalogram.png (if gnuplot is installed): log(1 + |W|) over two drive periods
// (17.0–17.8 s) of each signal, and the frames of the whole run.
#include "common/gnuplot.hpp"

#include <phm/cwt.hpp>
#include <phm/dynamics.hpp>
#include <phm/io.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

struct Signal {
  std::string name;
  std::string title;
  phm::Vector alpha;
  double t0 = 0.0;  // time of the first sample [s]
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "section6_output";
  std::filesystem::create_directories(out);
  const double fs = 1000.0;

  std::vector<Signal> signals;
  if (argc > 3) {
    const auto table = phm::io::read_csv(argv[2]);
    std::string title = argv[2];
    title.append(" : ").append(argv[3]);
    signals.push_back({"csv", title, table.column(argv[3]), 0.0});
  } else {
    namespace dyn = phm::dynamics;
    const dyn::Drivetrain drivetrain;
    const auto modes = dyn::paper_modes();
    const dyn::ScenarioOptions options;  // the reference scenario (docs/reference_scenario.md), seed 42
    // Mode indices 0 and 9 so that the noise streams equal those of the full ten-mode scenario.
    for (const auto& [name, index, title] : {std::tuple{"M0", std::size_t{0}, "healthy (Mode 0)"},
                                              std::tuple{"M9", std::size_t{9}, "severe (Mode 9)"}}) {
      const auto record = dyn::simulate_mode(drivetrain, dyn::find_mode(modes, name), index, options);
      signals.push_back({name, title, record.alpha, record.t[0]});
    }
  }

  phm::cwt::CwtOptions options;  // reference scenario defaults: Morlet 6, L1, reflect padding, fs = 1 kHz
  options.sampling_rate = fs;
  std::vector<phm::plot::Panel> panels;
  for (const auto& s : signals) {
    const auto start = std::chrono::steady_clock::now();
    const auto cwt = phm::cwt::Cwt<double>::from_frequency_range(s.alpha.size(), 2.0, 400.0, 8.0, options);
    const double plan_s = seconds_since(start);
    const auto t1 = std::chrono::steady_clock::now();
    const phm::Matrix magnitude = cwt.magnitude(s.alpha);
    const double transform_s = seconds_since(t1);
    const auto t2 = std::chrono::steady_clock::now();
    const auto frames = cwt.frames(s.alpha);
    const double frames_s = seconds_since(t2);
    std::printf("%s: %ld samples, %ld scales (%.3g..%.3g Hz), FFT length %ld; plan %.1f ms, |W| %.1f ms, "
                "frames %.1f ms (%ld x %ld)\n",
                s.name.c_str(), static_cast<long>(s.alpha.size()), static_cast<long>(cwt.scale_count()),
                cwt.frequencies()[0], cwt.frequencies()[cwt.scale_count() - 1], static_cast<long>(cwt.fft_length()),
                1e3 * plan_s, 1e3 * transform_s, 1e3 * frames_s, static_cast<long>(frames.values.rows()),
                static_cast<long>(frames.values.cols()));

    phm::io::Table table;
    table.add_column("window_start_s", (frames.window_start.cast<double>().array() / fs + s.t0).matrix());
    for (phm::Index j = 0; j < frames.values.cols(); ++j)
      table.add_column(std::string("f").append(phm::io::format_number(frames.frequencies[j])), frames.values.col(j));
    phm::io::write_csv(out / ("section6_frames_" + s.name + ".csv"), table);

    // Scalogram excerpt: two drive periods (0.8 s) starting 16 s into the kept signal (or at 0).
    const auto n = s.alpha.size();
    const phm::Index first = n > 16800 ? 16000 : 0;
    const phm::Index count = std::min<phm::Index>(800, n - first);
    phm::plot::Heatmap h;
    h.title = std::string(s.title).append(": log(1 + |W|)");
    h.xlabel = "t [s]";
    h.ylabel = "f [Hz]";
    h.log_y = true;
    for (phm::Index i = 0; i < count; i += 2) h.x.push_back(s.t0 + static_cast<double>(first + i) / fs);
    h.y.assign(cwt.frequencies().data(), cwt.frequencies().data() + cwt.scale_count());
    h.z.resize(cwt.scale_count(), static_cast<phm::Index>(h.x.size()));
    for (phm::Index j = 0; j < cwt.scale_count(); ++j)
      for (phm::Index c = 0; c < h.z.cols(); ++c) h.z(j, c) = std::log1p(magnitude(first + 2 * c, j));
    panels.emplace_back(h);

    phm::plot::Heatmap f;
    f.title = std::string(s.title).append(": frames (mean log(1 + |W|) per 0.1 s window)");
    f.xlabel = "t [s]";
    f.ylabel = "f [Hz]";
    f.log_y = true;
    for (phm::Index w = 0; w < frames.values.rows(); ++w)
      f.x.push_back(s.t0 + static_cast<double>(frames.window_start[w]) / fs);
    f.y = h.y;
    f.z = frames.values.transpose();
    panels.emplace_back(f);
  }

  std::string error;
  if (phm::plot::render_png(panels, out / "section6_scalogram.png", 1000, 360, &error))
    std::printf("figure: %s\n", (out / "section6_scalogram.png").string().c_str());
  else
    std::printf("figure skipped: %s\n", error.c_str());
  return 0;
}
