// Regression: a stuck bearing whose breakaway torque is zero at the start used to make
// simulate() throw from TOMS 748 ("Parameters a and b do not bracket the root"). The start now
// counts as an immediate breakaway, and a failed event location is a status, never an exception.
#include <catch2/catch.hpp>

#include <phm/dynamics.hpp>

#include <cmath>
#include <numbers>

using namespace phm::dynamics;

namespace {
Drivetrain sine_driven_rigid(double amplitude) {
  Drivetrain d;
  d.rigid = true;
  d.motor_inertia = 0.25;
  d.load_inertia = 0.75;  // J = 1
  d.drive.kind = DriveKind::sine;
  d.drive.sine = Sine<double>{amplitude, 1.0, 0.0, 0.0, 0.0};
  return d;
}
SimulationOptions tight(double duration) {
  SimulationOptions o;
  o.duration = duration;
  o.sample_rate = 1000;
  o.integrator.rel_tol = 1e-12;
  o.integrator.abs_tol = 1e-14;
  return o;
}
}  // namespace

TEST_CASE("simulate: zero breakaway torque at rest breaks loose at t = 0 (no exception)", "[dynamics][regression]") {
  for (const double sign : {1.0, -1.0}) {
    Drivetrain d = sine_driven_rigid(sign);
    d.friction.tau_pos = {{0.0, 0.0}};  // frictionless bearing: ω = ±(1 − cos 2πt)/(2π J)
    Trajectory tr;
    REQUIRE_NOTHROW(tr = simulate(d, tight(2.0)));
    REQUIRE(tr.stats.status == Status::ok);
    REQUIRE(!tr.events.empty());
    CHECK(tr.events.front().time == 0.0);
    CHECK(tr.events.front().to == (sign > 0 ? FrictionMode::forward : FrictionMode::backward));
    double worst = 0;
    for (phm::Index k = 0; k < tr.t.size(); ++k) {
      const double w = sign * (1 - std::cos(2 * std::numbers::pi * tr.t[k])) / (2 * std::numbers::pi);
      worst = std::max(worst, std::abs(tr.omega[k] - w));
    }
    CHECK(worst <= 1e-10);  // analytic solution, rtol 1e-12
  }
}

TEST_CASE("simulate: a friction time factor 0 at t = 0 (a brake not yet applied) breaks loose at once",
          "[dynamics][regression]") {
  Drivetrain d = sine_driven_rigid(10.0);
  d.friction.tau_pos = {{0.0, 1.0}};
  d.friction.tau_scale = {{0.0, 0.0}, {1.0, 1.0}};  // breakaway torque t·1 N·m, 0 at the start
  Trajectory tr;
  REQUIRE_NOTHROW(tr = simulate(d, tight(0.5)));
  REQUIRE(tr.stats.status == Status::ok);
  REQUIRE(!tr.events.empty());
  CHECK(tr.events.front().time == 0.0);
  CHECK(tr.events.front().to == FrictionMode::forward);
  // Sliding from t = 0: J ω̇ = 10 sin 2πt − t, so ω = 10(1 − cos 2πt)/2π − t²/2 while ω > 0.
  for (phm::Index k = 0; k < tr.t.size(); ++k) {
    const double t = tr.t[k];
    if (t > 0.45) break;
    CHECK(std::abs(tr.omega[k] - (10 * (1 - std::cos(2 * std::numbers::pi * t)) / (2 * std::numbers::pi) - t * t / 2)) <=
          1e-10);
  }
}

TEST_CASE("rotational: zero breakaway torque at rest and a brake with normal force 0 at t = 0 break loose at once",
          "[dynamics][regression][rotational]") {
  namespace rot = phm::dynamics::rotational;
  rot::Options o;
  o.duration = 2;
  o.rel_tol = 1e-12;
  o.abs_tol = 1e-14;
  {
    rot::Model m;  // bearing with tau_pos = {{0, 0}}: frictionless, ω = (1 − cos 2πt)/2π
    auto src = m.add(rot::Torque{.name = "torque", .tau = Sine<double>{1.0, 1.0, 0.0, 0.0, 0.0}});
    auto j = m.add(rot::Inertia{.name = "j", .J = 1});
    auto b = m.add(rot::BearingFriction{.name = "bearing", .tau_pos = {{0.0, 0.0}}});
    m.connect(src.flange(), j.a);
    m.connect(j.b, b.a);
    rot::Result r;
    REQUIRE_NOTHROW(r = rot::simulate(m, o));
    REQUIRE(r.status == Status::ok);
    const phm::Vector w = r.column("j.w");
    for (phm::Index k = 0; k < r.t.size(); ++k)
      CHECK(std::abs(w[k] - (1 - std::cos(2 * std::numbers::pi * r.t[k])) / (2 * std::numbers::pi)) <= 1e-10);
  }
  {
    rot::Model m;  // brake with f_normalized = t: τ = 0.5·t while sliding, ω = 10(1 − cos 2πt)/2π − t²/4
    auto src = m.add(rot::Torque{.name = "torque", .tau = Sine<double>{10.0, 1.0, 0.0, 0.0, 0.0}});
    auto j = m.add(rot::Inertia{.name = "j", .J = 1});
    auto b = m.add(rot::Brake{.name = "brake", .fn_max = 1, .f_normalized = Ramp<double>{1.0, 1.0, 0.0, 0.0}});
    m.connect(src.flange(), j.a);
    m.connect(j.b, b.a);
    rot::Options shorter = o;
    shorter.duration = 0.45;
    rot::Result r;
    REQUIRE_NOTHROW(r = rot::simulate(m, shorter));
    REQUIRE(r.status == Status::ok);
    REQUIRE(!r.events.empty());
    CHECK(r.events.front().time == 0.0);
    const phm::Vector w = r.column("j.w");
    for (phm::Index k = 0; k < r.t.size(); ++k) {
      const double t = r.t[k];
      CHECK(std::abs(w[k] - (10 * (1 - std::cos(2 * std::numbers::pi * t)) / (2 * std::numbers::pi) - t * t / 4)) <= 1e-9);
    }
  }
}
