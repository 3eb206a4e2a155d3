// The MSL Rotational examples (rotational::msl) against independent SciPy references
// (tests/data/dynamics/make_msl_references.py) within the csv-compare tube of MSL's regression
// tests: |phm − reference| <= 0.002 · (range of the reference signal) at every reference time.
// PHM_MSL_REPORT=1 prints the worst relative error per signal (the docs/msl_examples.md table).
#include <catch2/catch.hpp>

#include <phm/dynamics.hpp>
#include <phm/io.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace rot = phm::dynamics::rotational;

namespace {

/// Worst |a − ref| / range(ref) over the reference times (phm samples the same instants).
double worst_tube_error(const rot::Result& r, const rot::Options& o, const phm::io::Table& ref, const std::string& signal) {
  const phm::Vector t = ref.column("t"), y = ref.column(signal), mine = r.column(signal);
  const double range = std::max(y.maxCoeff() - y.minCoeff(), 1e-12);
  double worst = 0;
  for (phm::Index k = 0; k < t.size(); ++k) {
    const auto i = static_cast<phm::Index>(std::llround(t[k] * o.sample_rate));
    REQUIRE(i < mine.size());
    REQUIRE(std::abs(r.t[i] - t[k]) < 1e-9);
    worst = std::max(worst, std::abs(mine[i] - y[k]) / range);
  }
  return worst;
}

void check_example(const rot::msl::Example& e) {
  const rot::Result r = rot::simulate(e.model, e.options);
  REQUIRE(r.status == phm::dynamics::Status::ok);
  const phm::io::Table ref = phm::io::read_csv(std::string(PHM_TEST_DATA_DIR) + "/dynamics/msl_" + e.name + ".csv");
  for (const std::string& signal : ref.names()) {
    if (signal == "t") continue;
    const double worst = worst_tube_error(r, e.options, ref, signal);
    if (std::getenv("PHM_MSL_REPORT") != nullptr) std::printf("%s %s %.3g\n", e.name.c_str(), signal.c_str(), worst);
    INFO(e.name << " " << signal << ": worst error " << worst << " of the signal range");
    CHECK(worst <= 0.002);
  }
}

}  // namespace

TEST_CASE("MSL First and FirstGrounded within the tube of a SciPy reference", "[dynamics][msl]") {
  check_example(rot::msl::first());
  check_example(rot::msl::first_grounded());
}
TEST_CASE("MSL Friction within the tube of a SciPy reference", "[dynamics][msl]") { check_example(rot::msl::friction()); }
TEST_CASE("MSL Backlash within the tube of a SciPy reference", "[dynamics][msl]") { check_example(rot::msl::backlash()); }
TEST_CASE("MSL ElasticBearing within the tube of a SciPy reference", "[dynamics][msl]") {
  check_example(rot::msl::elastic_bearing());
}
TEST_CASE("MSL CoupledClutches within the tube of a SciPy reference", "[dynamics][msl]") {
  check_example(rot::msl::coupled_clutches());
}
TEST_CASE("MSL OneWayClutch within the tube of a SciPy reference", "[dynamics][msl]") {
  check_example(rot::msl::one_way_clutch());
}
TEST_CASE("MSL SimpleGearShift within the tube of a SciPy reference", "[dynamics][msl]") {
  check_example(rot::msl::simple_gear_shift());
}
TEST_CASE("MSL TestFriction within the tube of a SciPy reference", "[dynamics][msl]") {
  check_example(rot::msl::test_friction());
}

TEST_CASE("MSL examples: the energy ledger closes", "[dynamics][msl]") {
  for (rot::msl::Example& e : rot::msl::all_examples()) {
    e.options.track_energy = true;
    const rot::Result r = rot::simulate(e.model, e.options);
    REQUIRE(r.status == phm::dynamics::Status::ok);
    const phm::Vector residual = r.column("energy.residual"), kinetic = r.column("energy.kinetic");
    const phm::Vector work = r.column("energy.work"), dissipated = r.column("energy.dissipated");
    const double scale = std::max({kinetic.cwiseAbs().maxCoeff(), work.cwiseAbs().maxCoeff(), 1.0});
    INFO(e.name << ": residual " << residual.cwiseAbs().maxCoeff() << " J of " << scale << " J");
    CHECK(residual.cwiseAbs().maxCoeff() <= 1e-6 * scale);
    CHECK(dissipated.minCoeff() >= -1e-6 * scale);  // passive elements never give back more than they stored
  }
}

TEST_CASE("MSL SimpleGearShift: after the shift engine and load turn together along the closed form",
          "[dynamics][msl]") {
  // Clutch locked, brake free: ratio 1 and (J_e + J_l) ω̇ = 20 − 20 (ω/ω_n)², whose solution from
  // (t_L, ω_L) is ω = ω_n tanh(20 (t − t_L) / ((J_e + J_l) ω_n) + atanh(ω_L / ω_n)).
  const rot::msl::Example e = rot::msl::simple_gear_shift();
  const rot::Result r = rot::simulate(e.model, e.options);
  REQUIRE(r.status == phm::dynamics::Status::ok);
  double t_lock = -1;
  for (const auto& ev : r.events)
    if (ev.component == "clutch" && ev.to == phm::dynamics::FrictionMode::stuck) t_lock = ev.time;
  REQUIRE(t_lock > 2.0);
  REQUIRE(t_lock < 2.2);
  const phm::Vector we = r.column("engine.w"), wl = r.column("load.w");
  const auto k0 = static_cast<phm::Index>(std::ceil(t_lock * e.options.sample_rate));
  const double wn = 10.471975511966, j = 11.0;
  // ω at t_lock from the first sample after it, backwards along the same closed form.
  const double w_first = wl[k0], t_first = r.t[k0];
  const double c0 = std::atanh(w_first / wn) - 20 * t_first / (j * wn);
  double worst = 0;
  for (phm::Index k = k0; k < r.t.size(); ++k) {
    CHECK(std::abs(we[k] - wl[k]) <= 1e-9);
    worst = std::max(worst, std::abs(wl[k] - wn * std::tanh(20 * r.t[k] / (j * wn) + c0)));
  }
  CHECK(worst <= 1e-7);
}

TEST_CASE("MSL LossyGearDemo1 within the tube of a hand-reduced SciPy reference", "[dynamics][msl]") {
  const rot::msl::Example e = rot::msl::lossy_gear_demo1();
  check_example(e);
  // The gear takes all modes (MSL's documentation): backward, stuck, forward, stuck, backward.
  const rot::Result r = rot::simulate(e.model, e.options);
  std::vector<phm::dynamics::FrictionMode> modes;
  for (const auto& ev : r.events)
    if (ev.component == "gear") modes.push_back(ev.to);
  using M = phm::dynamics::FrictionMode;
  CHECK(modes == std::vector<M>{M::backward, M::stuck, M::forward, M::stuck, M::backward});
}
