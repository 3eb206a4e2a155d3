// Documented behaviours that had no test: every Mode and ScenarioOptions field survives its JSON
// file with a non-default value (checked field by field on the typed struct, so a field that the
// writer and the reader both forget fails), and the sensor chain σ(t) = σ·noise_scale·(1 +
// noise_growth·t) plus alpha_bias (docs/dynamics.md, include/phm/dynamics/modes.hpp).
#include <phm/dynamics.hpp>

#include <catch2/catch.hpp>

#include <cmath>

#include "support/tolerance.hpp"

using phm::test::IsClose;
using namespace phm::dynamics;

namespace {

// A mode whose every field differs from the default Mode{}.
Mode unusual_mode() {
  Mode m;
  m.name = "Mx";
  m.healthy = true;
  m.bearing_tau = 0.0417;
  m.bearing_tau_schedule = {{0.0, 0.031}, {2.5, 0.044}, {7.0, 0.052}};
  m.disturbance.kind = DisturbanceKind::exp_growth;
  m.disturbance.initial_amplitude = 0.0031;
  m.disturbance.growth_rate = 0.2125;
  m.disturbance.start_time = 1.75;
  m.drive_scale = 0.8125;
  m.ripple_amplitude = 0.0065;
  m.ripple_frequency = 37.5;
  m.alpha_bias = -0.375;
  m.noise_scale = 1.625;
  m.noise_growth = 0.0625;
  return m;
}

}  // namespace

TEST_CASE("mode JSON: every field with a non-default value survives write and read", "[dynamics][unit][roundtrip]") {
  const Mode m = unusual_mode();
  const Mode defaults;
  REQUIRE(m.name != defaults.name);
  REQUIRE(m.noise_growth != defaults.noise_growth);
  const Mode back = mode_from_json(nlohmann::json::parse(mode_to_json(m).dump()));
  CHECK(back.name == m.name);
  CHECK(back.healthy == m.healthy);
  CHECK(back.bearing_tau == m.bearing_tau);
  CHECK(back.bearing_tau_schedule == m.bearing_tau_schedule);
  CHECK(back.disturbance.kind == m.disturbance.kind);
  CHECK(back.disturbance.initial_amplitude == m.disturbance.initial_amplitude);
  CHECK(back.disturbance.growth_rate == m.disturbance.growth_rate);
  CHECK(back.disturbance.start_time == m.disturbance.start_time);
  CHECK(back.drive_scale == m.drive_scale);
  CHECK(back.ripple_amplitude == m.ripple_amplitude);
  CHECK(back.ripple_frequency == m.ripple_frequency);
  CHECK(back.alpha_bias == m.alpha_bias);
  CHECK(back.noise_scale == m.noise_scale);
  CHECK(back.noise_growth == m.noise_growth);

  // The other two amplitude laws keep their own fields.
  Mode c = m;
  c.name = "Mc";
  c.disturbance = {};
  c.disturbance.kind = DisturbanceKind::constant;
  c.disturbance.amplitude = 0.0045;
  Mode s = m;
  s.name = "Ms";
  s.disturbance = {};
  s.disturbance.kind = DisturbanceKind::schedule;
  s.disturbance.schedule = {{0.0, 0.0}, {3.0, 0.002}, {6.0, 0.009}};
  const auto modes = modes_from_json(nlohmann::json::parse(modes_document({m, c, s}).dump()));
  REQUIRE(modes.size() == 3);
  CHECK(modes[1].disturbance.kind == DisturbanceKind::constant);
  CHECK(modes[1].disturbance.amplitude == 0.0045);
  CHECK(modes[2].disturbance.kind == DisturbanceKind::schedule);
  CHECK(modes[2].disturbance.schedule == s.disturbance.schedule);
  CHECK(modes[0].bearing_tau_schedule == m.bearing_tau_schedule);
}

TEST_CASE("scenario JSON: every field with a non-default value survives write and read", "[dynamics][unit][roundtrip]") {
  ScenarioOptions o;
  o.duration = 7.5;
  o.sample_rate = 2048;
  o.transient = 0.625;
  o.alpha_noise = 0.375;
  o.friction_jitter = 0.0125;
  o.seed = 18446744073709551557ULL;  // above 2^63: an unsigned JSON number
  o.threads = 3;
  o.integrator.abs_tol = 3e-11;
  o.integrator.rel_tol = 2e-9;
  o.integrator.max_step = 5e-4;
  o.integrator.initial_step = 2e-6;
  o.integrator.event_tol = 5e-14;
  o.integrator.max_steps = 123456;
  o.integrator.track_energy = true;
  o.integrator.fixed_step = 1.25e-4;
  const ScenarioOptions b = scenario_from_json(nlohmann::json::parse(scenario_to_json(o).dump()));
  CHECK(b.duration == o.duration);
  CHECK(b.sample_rate == o.sample_rate);
  CHECK(b.transient == o.transient);
  CHECK(b.alpha_noise == o.alpha_noise);
  CHECK(b.friction_jitter == o.friction_jitter);
  CHECK(b.seed == o.seed);
  CHECK(b.threads == o.threads);
  CHECK(b.integrator.abs_tol == o.integrator.abs_tol);
  CHECK(b.integrator.rel_tol == o.integrator.rel_tol);
  CHECK(b.integrator.max_step == o.integrator.max_step);
  CHECK(b.integrator.initial_step == o.integrator.initial_step);
  CHECK(b.integrator.event_tol == o.integrator.event_tol);
  CHECK(b.integrator.max_steps == o.integrator.max_steps);
  // track_energy is not a key of the scenario file (docs/dynamics.md lists the integrator keys):
  // ModeRecord carries no energy columns, so a scenario never needs it and it reads back false.
  CHECK_FALSE(b.integrator.track_energy);
  CHECK(b.integrator.fixed_step == o.integrator.fixed_step);
}

TEST_CASE("sensor chain: alpha = alpha_clean + bias + sigma*noise_scale*(1 + noise_growth*t)*z", "[dynamics][unit]") {
  ScenarioOptions o;
  o.duration = 4;
  o.transient = 1;
  o.alpha_noise = 0.5;
  Mode plain;  // noise_scale 1, growth 0, bias 0
  plain.name = "M0";
  Mode sensor = plain;
  sensor.alpha_bias = 0.25;
  sensor.noise_scale = 3;
  sensor.noise_growth = 0.5;
  const auto a = simulate_mode(Drivetrain{}, plain, 0, o), b = simulate_mode(Drivetrain{}, sensor, 0, o);
  REQUIRE(a.t.size() == 3000);
  REQUIRE(b.t.size() == a.t.size());
  // The sensor chain acts after the model: the clean signals are identical.
  CHECK(b.alpha_clean == a.alpha_clean);
  // Same seed, same stream: the deviates z are the same, so the two noises are proportional
  // with the documented factor. Rounding of a + b − a: |residual| ≲ 10 · 1e-16 · |alpha|.
  double s = 0, s2 = 0;
  for (phm::Index k = 0; k < a.t.size(); ++k) {
    const double za = (a.alpha[k] - a.alpha_clean[k]) / o.alpha_noise;
    const double expected = 0.25 + o.alpha_noise * 3 * (1 + 0.5 * b.t[k]) * za;
    CHECK_THAT(b.alpha[k] - b.alpha_clean[k], IsClose(expected, {.abs = 1e-12}));
    s += za;
    s2 += za * za;
  }
  // And z is standard normal: 3000 draws, 5 standard errors (mean 5/sqrt(n), variance 5·sqrt(2/n)).
  const double n = static_cast<double>(a.t.size()), mean = s / n, var = s2 / n - mean * mean;
  CHECK(std::abs(mean) < 5 / std::sqrt(n));
  CHECK(std::abs(var - 1) < 5 * std::sqrt(2 / n));
}

TEST_CASE("simulate: breakaway at peak*T(0) with peak > 1, then sliding at T(0)", "[dynamics][unit]") {
  Drivetrain d;
  d.rigid = true;
  d.motor_inertia = 0.25;
  d.load_inertia = 0.75;  // J = 1
  d.friction.tau_pos = {{0.0, 0.5}};
  d.friction.peak = 1.6;  // breakaway torque 0.8
  d.drive.kind = DriveKind::constant;
  d.drive.constant = 0.75;  // above T(0) = 0.5, below the breakaway torque: held
  const Trajectory held = simulate(d, {.duration = 1.0, .sample_rate = 100});
  CHECK(held.stats.status == Status::ok);
  CHECK(held.stats.events == 0);
  CHECK(held.phi.cwiseAbs().maxCoeff() == 0.0);
  CHECK(held.friction_torque.minCoeff() == 0.75);
  d.drive.constant = 0.85;  // above 0.8: breaks loose at once and slides against T(0) = 0.5
  const Trajectory slides = simulate(d, {.duration = 1.0, .sample_rate = 100});
  CHECK(slides.friction_mode.maxCoeff() == 1.0);
  for (phm::Index k = 0; k < slides.t.size(); ++k)
    CHECK_THAT(slides.omega[k], IsClose(0.35 * slides.t[k], {.abs = 1e-12}));  // polynomial: exact to rounding
}

TEST_CASE("simulate: spring_offset shifts the load's equilibrium to -offset", "[dynamics][unit]") {
  Drivetrain d;  // compliant, motor held by a bearing far stronger than the spring torque
  d.drive.kind = DriveKind::constant;
  d.drive.constant = 0;
  d.damping = 0;
  d.friction.tau_pos = {{0.0, 10.0}};
  d.spring_offset = 0.01;  // τ_sd = c(φm − φL − φ_rel0): from rest the load swings to −2·φ_rel0
  SimulationOptions o{.duration = 1.0, .sample_rate = 500};
  o.integrator.rel_tol = 1e-11;
  o.integrator.abs_tol = 1e-13;
  const Trajectory tr = simulate(d, o);
  const double wn = std::sqrt(d.stiffness / d.load_inertia);
  double max_err = 0;
  for (phm::Index k = 0; k < tr.t.size(); ++k)
    max_err = std::max(max_err, std::abs(tr.phi[k] - (-0.01) * (1 - std::cos(wn * tr.t[k]))));
  INFO("max |phi - closed form| = " << max_err);
  // The offset-free ringing test (closed_form_test.cpp) holds 1e-12 on an amplitude of 2e-4 rad; the
  // same rtol 1e-11 on this 50 times larger swing: 5e-11.
  CHECK(max_err < 5e-11);
  CHECK(tr.motor_phi.cwiseAbs().maxCoeff() == 0.0);
}
