// The numerical outcomes Status::chattering and Status::step_failure of simulate()
// (include/phm/dynamics/simulate.hpp, docs/dynamics.md §2 and §8), each provoked by the smallest
// input found that reaches it through the public options, and the truncation they promise.
#include <phm/dynamics.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

using namespace phm::dynamics;

namespace {

// A rigid joint whose disturbance pushes the motor speed towards 0 from both sides harder than
// the drive's margin over the Coulomb torque (0.55 − 0.5 < 0.1): at ω = 0 the holding torque
// 0.65 exceeds the breakaway torque 0.5 (slide forward), at ω > 0 the net torque is −0.05
// (decelerate back to 0). A Filippov sliding mode on ω = 0: the state machine can only switch
// forward → forward again and again at one instant.
Drivetrain zeno_joint() {
  Drivetrain d;
  d.rigid = true;
  d.friction.tau_pos = {{0.0, 0.5}};
  d.drive.kind = DriveKind::constant;
  d.drive.constant = 0.55;
  d.disturbance.kind = DisturbanceKind::custom;
  d.disturbance.custom = [](double, const DrivetrainState& x) { return x.motor_omega > 0 ? -0.1 : 0.1; };
  return d;
}

// A rigid joint whose torque jumps from 1.03 to 2 N·m just after t = 0 (the value at t = 0 is the
// left limit), starting to slide at once: every step from t = 0 straddles the jump.
Drivetrain jump_after_start() {
  Drivetrain d;
  d.rigid = true;
  d.drive.kind = DriveKind::custom;
  d.drive.custom = [](double t) { return t <= 0 ? 1.03 : 2.0; };
  return d;
}

}  // namespace

TEST_CASE("simulate: more than 100 events at one instant end the run with Status::chattering, truncated",
          "[dynamics][unit][status]") {
  // With a fixed step of 1e-14 s every forward → forward switch comes 10 steps (1e-13 s) after the
  // previous one, within the 1e-12 s that counts as "one instant". (The adaptive integrator's error
  // control keeps the steps near 1e-8 s here and the run ends at the step limit instead.)
  SimulationOptions o{.duration = 1.0, .sample_rate = 100};
  o.integrator.fixed_step = 1e-14;
  o.integrator.max_steps = 100'000;  // a broken counter ends at the step limit, not after minutes
  const Trajectory tr = simulate(zeno_joint(), o);
  CHECK(tr.stats.status == Status::chattering);
  // the first switch (events_at_same_time = 0) and then 101 more within 1e-12 s of each other
  CHECK(tr.stats.events == 102);
  CHECK(tr.events.size() == 102);
  CHECK(tr.stats.end_time < 2e-11);
  for (const Event& e : tr.events) CHECK(e.to == FrictionMode::forward);
  // truncated: only the samples before the end (here t = 0), every signal the same length
  REQUIRE(tr.t.size() == 1);
  CHECK(tr.t[0] == 0.0);
  CHECK(tr.omega.size() == 1);
  CHECK(tr.friction_torque.size() == 1);
  CHECK(tr.motor_alpha.size() == 1);
}

TEST_CASE("simulate: odeint's step control giving up is Status::step_failure, truncated, not an exception",
          "[dynamics][unit][status]") {
  // Pure relative control (abs_tol 0): on the motor speed, which is 0 at t = 0 with a slope
  // (1.03 − 0.03)/J, the error bound rel·dt·|ω̇(0)| shrinks with the step exactly like the error
  // of the jump, dt·|b1 − b1*|·Δτ/J (Dormand–Prince b1 − b1* = 71/57600), so no step is ever
  // accepted: the ratio 1.2e-3·0.97/(1e-4·1) ≈ 12 stays above 1 and odeint stops after 500
  // rejections. (With rel_tol 1e-8 the ratio is so large that the step shrinks by the floor factor
  // 1/5 and underflows to 0 before 500 rejections; the default abs_tol accepts a step near 1e-8 s.)
  SimulationOptions o{.duration = 1.0, .sample_rate = 100};
  o.integrator.abs_tol = 0;
  o.integrator.rel_tol = 1e-4;
  const Trajectory failed = simulate(jump_after_start(), o);
  CHECK(failed.stats.status == Status::step_failure);
  CHECK(failed.stats.steps == 0);
  CHECK(failed.stats.end_time == 0.0);
  CHECK(failed.t.size() == 0);  // truncated before the first accepted step: nothing sampled
  CHECK(failed.omega.size() == 0);
  // The same input with an absolute floor on the error bound runs to the end.
  o.integrator.abs_tol = 1e-10;
  const Trajectory ran = simulate(jump_after_start(), o);
  CHECK(ran.stats.status == Status::ok);
  CHECK(ran.t.size() == 100);
}

TEST_CASE("simulate: a step that produces a non-finite state is Status::step_failure, the samples before it kept",
          "[dynamics][unit][status]") {
  // An input that overflows (here +inf from t = 0.3 s on) makes the error estimate NaN, which
  // odeint's step control accepts; without this check the run reported ok with NaN samples.
  Drivetrain d;
  d.drive.kind = DriveKind::custom;
  d.drive.custom = [](double t) { return t > 0.3 ? std::numeric_limits<double>::infinity() : 0.0; };
  const Trajectory tr = simulate(d, {.duration = 1.0, .sample_rate = 100});
  CHECK(tr.stats.status == Status::step_failure);
  REQUIRE(tr.t.size() >= 30);  // t = 0 .. 0.29 s come from steps before the overflow
  CHECK(tr.t.size() <= 31);
  CHECK(tr.omega.allFinite());
  CHECK(tr.alpha.allFinite());
  CHECK(tr.stats.end_time <= 0.31);
}
