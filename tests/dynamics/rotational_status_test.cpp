// The numerical outcomes Status::chattering and Status::step_failure of the component library's
// simulate() (include/phm/dynamics/rotational.hpp, docs/dynamics.md §9), each provoked through
// the public Options by a small model, and the truncation they promise. The four-state
// simulate() has the same checks in status_outcomes_test.cpp; the guards here are separate code.
#include <phm/dynamics.hpp>

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <string_view>

using namespace phm::dynamics;
namespace rot = phm::dynamics::rotational;

namespace {

/// A torque on `flange` given by a function of time and the flange's speed (no next_kink: the
/// integrator is not told about its jumps, which is the point of these tests).
struct TestTorque {
  static constexpr std::array<std::string_view, 1> port_names{"flange"};
  std::string name = "test_torque";
  std::function<double(double, double)> tau;  // (t, ω) -> τ [N·m]
  double evaluate(rot::ForceContext& x) const {
    const double v = tau(x.t, x.w[0]);
    x.torque[0] = v;
    return v;
  }
};

/// An inertia J = 1 driven by `tau`, optionally with Coulomb bearing friction of `coulomb` N·m.
rot::Model driven_inertia(std::function<double(double, double)> tau, double coulomb) {
  rot::Model m;
  auto src = m.add(TestTorque{.name = "drive", .tau = std::move(tau)});
  auto j = m.add(rot::Inertia{.name = "j", .J = 1});
  m.connect(src.flange(), j.a);
  if (coulomb > 0) {
    auto b = m.add(rot::BearingFriction{.name = "bearing", .tau_pos = {{0.0, coulomb}}});
    m.connect(j.b, b.a);
  }
  return m;
}

}  // namespace

TEST_CASE("rotational::simulate: more than 100 events at one instant end the run with Status::chattering, truncated",
          "[dynamics][rotational][status]") {
  // A Filippov sliding mode on ω = 0: drive 0.55 N·m, a load of ∓0.1 N·m by the sign of ω,
  // Coulomb friction 0.5 N·m. Stuck at ω = 0 the holding torque 0.65 exceeds the breakaway
  // torque 0.5 (slide forward); sliding at ω > 0 the net torque is 0.55 − 0.1 − 0.5 = −0.05
  // (decelerate back to 0, lock). Each cycle is two events (forward → stuck → forward at one
  // instant). With max_step 1e-14 s a cycle takes 10 steps (1e-13 s), within the 1e-12 s that
  // counts as one instant. (With the default max_step the error control lets the sliding phase
  // grow to ~1e-8 s per cycle and the run ends at the step limit instead.)
  const rot::Model m = driven_inertia([](double, double w) { return 0.55 + (w > 0 ? -0.1 : 0.1); }, 0.5);
  rot::Options o{.duration = 1.0, .sample_rate = 100};
  o.max_step = 1e-14;
  o.max_steps = 100'000;  // a broken counter ends at the step limit, not after minutes
  const rot::Result r = rot::simulate(m, o);
  CHECK(r.status == Status::chattering);
  // the first event (count 0), then 101 more each within 1e-12 s of the previous one
  REQUIRE(r.events.size() == 102);
  CHECK(r.events.back().time < 1e-11);
  for (const rot::SwitchEvent& e : r.events) CHECK(e.component == "bearing");
  CHECK(r.events[0].to == FrictionMode::forward);
  CHECK(r.events[1].to == FrictionMode::stuck);
  // truncated: only the samples before the end (here t = 0), every column the same length
  REQUIRE(r.t.size() == 1);
  CHECK(r.t[0] == 0.0);
  CHECK(r.values.rows() == 1);
  CHECK(r.column("j.w").size() == 1);
}

TEST_CASE("rotational::simulate: odeint's step control giving up is Status::step_failure, truncated, not an exception",
          "[dynamics][rotational][status]") {
  // A torque jumping from 1.03 to 2 N·m just after t = 0 (1.03 at t = 0) on J = 1 at rest, with an
  // absolute tolerance so small that the control is relative: on ω (0 at t = 0, slope 1.03) the
  // error bound rel·dt·1.03 shrinks with the step like the error of the jump,
  // dt·|b1 − b1*|·0.97 (Dormand–Prince b1 − b1* = 71/57600), so no step is ever accepted: the
  // ratio 1.2e-3·0.97/(1e-4·1.03) ≈ 11 stays above 1 and odeint gives up after 500 rejections
  // (the step, shrinking by ~0.4 per rejection, is still ~1e-260 s then, far from underflow).
  auto jump = [](double t, double) { return t <= 0 ? 1.03 : 2.0; };
  rot::Options o{.duration = 1.0, .sample_rate = 100};
  o.abs_tol = 1e-300;
  o.rel_tol = 1e-4;
  rot::Result failed;
  REQUIRE_NOTHROW(failed = rot::simulate(driven_inertia(jump, 0), o));
  CHECK(failed.status == Status::step_failure);
  CHECK(failed.steps == 0);
  CHECK(failed.t.size() == 0);  // truncated before the first accepted step: nothing sampled
  CHECK(failed.values.rows() == 0);
  // The same input with the default absolute floor on the error bound runs to the end.
  o.abs_tol = 1e-10;
  const rot::Result ran = rot::simulate(driven_inertia(jump, 0), o);
  CHECK(ran.status == Status::ok);
  CHECK(ran.t.size() == 101);
}

TEST_CASE("rotational::simulate: a step that produces a non-finite state is Status::step_failure, the samples before it kept",
          "[dynamics][rotational][status]") {
  // A torque that overflows (+inf from t = 0.3 s on) makes the error estimate NaN, which odeint's
  // step control accepts; without the check after each step the run reported ok with NaN samples.
  const rot::Model m =
      driven_inertia([](double t, double) { return t > 0.3 ? std::numeric_limits<double>::infinity() : 0.0; }, 0);
  const rot::Result r = rot::simulate(m, {.duration = 1.0, .sample_rate = 100});
  CHECK(r.status == Status::step_failure);
  REQUIRE(r.t.size() >= 30);  // t = 0 .. 0.29 s come from steps before the overflow
  CHECK(r.t.size() <= 31);
  CHECK(r.values.allFinite());
}
