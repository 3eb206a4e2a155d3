// Regression of the paper's M0–M9 simulations against a capture taken before the component
// library was introduced (tests/data/dynamics/golden_m0_m9.csv, written by this test when
// PHM_WRITE_GOLDEN=1): the preset must reproduce it to 1e-12 relative.
#include <catch2/catch.hpp>

#include <phm/dynamics.hpp>
#include <phm/io.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

using namespace phm::dynamics;

namespace {
constexpr phm::Index golden_stride = 250;
const char* golden_path() { return PHM_TEST_DATA_DIR "/dynamics/golden_m0_m9.csv"; }

std::vector<ModeRecord> paper_records() {
  ScenarioOptions o;
  o.threads = 2;
  return run_scenario(Drivetrain{}, paper_modes(), o);
}

void write_golden(const std::vector<ModeRecord>& records) {
  std::ofstream out(golden_path());
  out << "mode,k,t,phi,omega,alpha,alpha_clean,motor_omega,friction_torque,steps,events\n";
  char buf[512];
  for (std::size_t m = 0; m < records.size(); ++m) {
    const ModeRecord& r = records[m];
    for (phm::Index k = 0; k < r.t.size(); k += golden_stride) {
      std::snprintf(buf, sizeof buf, "%zu,%ld,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%zu,%zu\n", m,
                    static_cast<long>(k), r.t[k], r.phi[k], r.omega[k], r.alpha[k], r.alpha_clean[k], r.motor_omega[k],
                    r.friction_torque[k], r.stats.steps, r.stats.events);
      out << buf;
    }
  }
}
}  // namespace

TEST_CASE("preset: M0-M9 reproduce the pre-refactoring capture to 1e-12 relative", "[dynamics][regression]") {
  const auto records = paper_records();
  if (std::getenv("PHM_WRITE_GOLDEN") != nullptr) write_golden(records);
  if (const char* full = std::getenv("PHM_DUMP_FULL")) {  // bitwise comparison during development
    std::ofstream out(full);
    for (const ModeRecord& r : records)
      for (const phm::Vector* v : {&r.t, &r.phi, &r.omega, &r.alpha, &r.alpha_clean, &r.motor_phi, &r.motor_omega,
                                   &r.motor_alpha, &r.drive_torque, &r.friction_torque, &r.disturbance_torque,
                                   &r.friction_mode})
        for (phm::Index k = 0; k < v->size(); ++k) out << std::hexfloat << (*v)[k] << '\n';
  }
  const phm::io::Table golden = phm::io::read_csv(golden_path());
  REQUIRE(golden.rows() == 760);
  const char* names[] = {"t", "phi", "omega", "alpha", "alpha_clean", "motor_omega", "friction_torque"};
  std::vector<phm::Vector> columns;
  for (const char* name : names) columns.push_back(golden.column(name));
  const phm::Vector mode = golden.column("mode"), index = golden.column("k"), events = golden.column("events");
  double worst = 0;
  for (phm::Index row = 0; row < mode.size(); ++row) {
    const ModeRecord& r = records.at(static_cast<std::size_t>(mode[row]));
    const auto k = static_cast<phm::Index>(index[row]);
    const phm::Vector* signals[] = {&r.t, &r.phi, &r.omega, &r.alpha, &r.alpha_clean, &r.motor_omega,
                                    &r.friction_torque};
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const double g = columns[c][row];
      worst = std::max(worst, std::abs((*signals[c])[k] - g) / std::max(1.0, std::abs(g)));
    }
    CHECK(static_cast<double>(r.stats.events) == events[row]);
  }
  INFO("worst relative difference " << worst);
  CHECK(worst <= 1e-12);
}
