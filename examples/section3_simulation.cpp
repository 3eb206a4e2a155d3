// Paper §3, Fig. 3: angular acceleration of the load under trapezoidal operation, healthy
// (Mode 0) and severe degradation (Mode 9), from the Modelica-equivalent drivetrain model.
//
//   build/examples/section3_simulation [output_dir]      (default: section3_output)
//
// Writes <dir>/section3_M0.csv and <dir>/section3_M9.csv (t, phi, omega, alpha, alpha_clean,
// motor speed, friction mode), <dir>/section3_fig3.png (if gnuplot is installed) and prints
// a short summary: RMS of α, the integration statistics and the wall time.
#include "common/gnuplot.hpp"

#include <phm/dynamics.hpp>
#include <phm/io.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <vector>

int main(int argc, char** argv) {
  namespace dyn = phm::dynamics;
  const std::filesystem::path out = argc > 1 ? argv[1] : "section3_output";
  std::filesystem::create_directories(out);

  // Reference scenario (docs/reference_scenario.md): 20 s per mode at 1 kHz, first second dropped, α noise σ = 1.
  const dyn::Drivetrain drivetrain;
  const auto table = dyn::paper_modes();
  const std::vector<dyn::Mode> modes = {dyn::find_mode(table, "M0"), dyn::find_mode(table, "M9")};
  dyn::ScenarioOptions options;
  const auto start = std::chrono::steady_clock::now();
  // Mode indices 0 and 9 so that the noise equals that of the full ten-mode scenario.
  std::vector<dyn::ModeRecord> records = {dyn::simulate_mode(drivetrain, modes[0], 0, options),
                                          dyn::simulate_mode(drivetrain, modes[1], 9, options)};
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::vector<phm::plot::Panel> panels;
  for (const auto& r : records) {
    phm::io::Table t;
    t.add_column("t", r.t);
    t.add_column("phi", r.phi);
    t.add_column("omega", r.omega);
    t.add_column("alpha", r.alpha);
    t.add_column("alpha_clean", r.alpha_clean);
    t.add_column("motor_omega", r.motor_omega);
    t.add_column("friction_mode", r.friction_mode);
    phm::io::write_csv(out / ("section3_" + r.name + ".csv"), t);
    const double rms = std::sqrt(r.alpha_clean.squaredNorm() / static_cast<double>(r.alpha_clean.size()));
    std::printf("%s: %zu samples, RMS alpha (model) %.4f rad/s^2, %zu steps, %zu friction events, status %s\n",
                r.name.c_str(), static_cast<std::size_t>(r.t.size()), rms, r.stats.steps, r.stats.events,
                std::string(dyn::to_string(r.stats.status)).c_str());

    phm::plot::Figure f;
    f.title = r.name == "M0" ? "(a) healthy (Mode 0)" : "(b) severe degradation (Mode 9)";
    f.xlabel = "t [s]";
    f.ylabel = "alpha [rad/s^2]";
    f.series.push_back({"measured (sigma = 1 rad/s^2)", {r.t.data(), r.t.data() + r.t.size()},
                        {r.alpha.data(), r.alpha.data() + r.alpha.size()}, "lines lc rgb '#b0b0b0'"});
    f.series.push_back({"model", {r.t.data(), r.t.data() + r.t.size()},
                        {r.alpha_clean.data(), r.alpha_clean.data() + r.alpha_clean.size()}, "lines lw 1"});
    panels.emplace_back(f);
  }
  // Zoom on two drive periods late in the run, where the M9 disturbance is largest.
  phm::plot::Figure zoom{"(c) two drive periods, 18.0-18.8 s (model output)", "t [s]", "alpha [rad/s^2]", {}, false,
                         "set xrange [18.0:18.8]"};
  for (const auto& r : records) {
    std::vector<double> x, y;
    for (phm::Index i = 0; i < r.t.size(); ++i)
      if (r.t[i] >= 18.0 && r.t[i] <= 18.8) {
        x.push_back(r.t[i]);
        y.push_back(r.alpha_clean[i]);
      }
    zoom.series.push_back({r.name, x, y, "lines lw 1.5"});
  }
  panels.emplace_back(zoom);

  std::string error;
  if (phm::plot::render_png(panels, out / "section3_fig3.png", 1000, 380, &error))
    std::printf("figure: %s\n", (out / "section3_fig3.png").string().c_str());
  else
    std::printf("figure skipped: %s\n", error.c_str());
  std::printf("simulated 2 x 20 s in %.3f s wall time\n", seconds);
  return 0;
}
