// The simulator against closed-form solutions (rigid and two-inertia cases).
#include <catch2/catch.hpp>

#include <phm/dynamics.hpp>

#include <cmath>
#include <numbers>
#include <vector>

#include "support/tolerance.hpp"

using phm::test::IsClose;

using namespace phm::dynamics;

namespace {

/// One inertia J = jm + jl with Coulomb friction tau_b (rigid variant).
Drivetrain rigid(double jm, double jl, double tau_b) {
  Drivetrain d;
  d.rigid = true;
  d.motor_inertia = jm;
  d.load_inertia = jl;
  d.friction.tau_pos = {{0.0, tau_b}};
  return d;
}

SimulationOptions grid(double duration, double fs) {
  SimulationOptions o;
  o.duration = duration;
  o.sample_rate = fs;
  return o;
}

}  // namespace

TEST_CASE("simulate: a constant torque below breakaway keeps the inertia stuck", "[dynamics][unit]") {
  Drivetrain d = rigid(0.4, 0.6, 0.5);
  d.drive.kind = DriveKind::constant;
  d.drive.constant = 0.49;
  const Trajectory tr = simulate(d, grid(2.0, 100));
  CHECK(tr.stats.status == Status::ok);
  CHECK(tr.stats.events == 0);
  CHECK(tr.phi.cwiseAbs().maxCoeff() == 0.0);  // exactly at rest: the stuck mode has zero derivatives
  CHECK(tr.alpha.cwiseAbs().maxCoeff() == 0.0);
  CHECK(tr.friction_torque.minCoeff() == 0.49);  // the bearing holds the whole drive torque
  CHECK(tr.friction_mode.cwiseAbs().maxCoeff() == 0.0);
}

TEST_CASE("simulate: a constant torque above breakaway accelerates at (tau - tau_b)/J", "[dynamics][unit]") {
  Drivetrain d = rigid(0.4, 0.6, 0.5);
  d.drive.kind = DriveKind::constant;
  d.drive.constant = -0.8;  // backward
  const Trajectory tr = simulate(d, grid(2.0, 100));
  const double a = (-0.8 + 0.5) / 1.0;
  REQUIRE(tr.t.size() == 200);
  for (phm::Index k = 0; k < tr.t.size(); ++k) {
    // Polynomial solution: dopri5 is exact for it up to rounding (1e-12 relative).
    CHECK_THAT(tr.omega[k], IsClose(a * tr.t[k], {.abs = 1e-12}));
    CHECK_THAT(tr.phi[k], IsClose(0.5 * a * tr.t[k] * tr.t[k], {.abs = 1e-12}));
    CHECK(tr.alpha[k] == Approx(a).epsilon(1e-14));
  }
  CHECK(tr.friction_mode.maxCoeff() == -1.0);
}

TEST_CASE("simulate: sine-driven inertia with Coulomb friction (MSL TestFriction) matches the analytic solution",
          "[dynamics][reference]") {
  // ModelicaTest.Rotational.TestFriction: J = 1, tau_pos = [0, 1], torque 10 sin(2π t).
  Drivetrain d = rigid(0.25, 0.75, 1.0);
  d.drive.kind = DriveKind::sine;
  d.drive.sine = Sine<double>{10.0, 1.0, 0.0, 0.0, 0.0};
  SimulationOptions o = grid(1.101, 1000);  // samples up to t = 1.1
  o.integrator.rel_tol = 1e-12;
  o.integrator.abs_tol = 1e-14;
  const Trajectory tr = simulate(d, o);
  REQUIRE(tr.stats.status == Status::ok);
  REQUIRE(tr.events.size() == 2);
  const double pi = std::numbers::pi;
  const double t0 = std::asin(0.1) / (2 * pi);  // breakaway: 10 sin(2π t0) = 1
  CHECK(tr.events[0].from == FrictionMode::stuck);
  CHECK(tr.events[0].to == FrictionMode::forward);
  // Event location: TOMS 748 bracket 1e-13 s on a 1e-12-accurate dense output.
  CHECK_THAT(tr.events[0].time, IsClose(t0, {.abs = 1e-12}));
  // Direct reversal (no sticking: the holding torque exceeds 1 at w = 0), at the analytic root
  // t1 of (10/2π)(cos 2πt0 − cos 2πt1) = t1 − t0 (root by bisection: 0.830284774489).
  CHECK(tr.events[1].from == FrictionMode::forward);
  CHECK(tr.events[1].to == FrictionMode::backward);
  CHECK_THAT(tr.events[1].time, IsClose(0.830284774489, {.abs = 1e-11}));
  const double t1 = tr.events[1].time;
  auto w_forward = [&](double t) { return 10 / (2 * pi) * (std::cos(2 * pi * t0) - std::cos(2 * pi * t)) - (t - t0); };
  auto phi_forward = [&](double t) {
    return 10 / (2 * pi) * (std::cos(2 * pi * t0) * (t - t0) - (std::sin(2 * pi * t) - std::sin(2 * pi * t0)) / (2 * pi)) -
           0.5 * (t - t0) * (t - t0);
  };
  double max_err = 0;
  for (phm::Index k = 0; k < tr.t.size(); ++k) {
    const double t = tr.t[k];
    double w, phi;
    if (t < t0) {
      w = 0;
      phi = 0;
    } else if (t < t1) {
      w = w_forward(t);
      phi = phi_forward(t);
    } else {
      w = 10 / (2 * pi) * (std::cos(2 * pi * t1) - std::cos(2 * pi * t)) + (t - t1);
      phi = phi_forward(t1) + 10 / (2 * pi) * (std::cos(2 * pi * t1) * (t - t1) -
                                                (std::sin(2 * pi * t) - std::sin(2 * pi * t1)) / (2 * pi)) +
            0.5 * (t - t1) * (t - t1);
    }
    max_err = std::max({max_err, std::abs(tr.omega[k] - w), std::abs(tr.phi[k] - phi)});
  }
  CHECK(max_err < 1e-10);  // rtol 1e-12 over ~1000 steps
  CHECK_THAT(tr.phi[1100], IsClose(1.078281469695, {.abs = 1e-11}));   // analytic value
  CHECK_THAT(tr.omega[1100], IsClose(-0.248646256466, {.abs = 1e-11}));
}

TEST_CASE("simulate: with the motor held by the bearing the load rings at sqrt(c/JL)", "[dynamics][unit]") {
  Drivetrain d;  // compliant drivetrain, drive off, constant torque on the load
  d.drive.kind = DriveKind::constant;
  d.drive.constant = 0;
  d.damping = 0;
  d.friction.tau_pos = {{0.0, 10.0}};  // far above the spring torque: the motor never moves
  d.disturbance.kind = DisturbanceKind::constant;
  d.disturbance.amplitude = 0.01;
  d.disturbance_frequency = 0;
  d.disturbance_phase = std::numbers::pi / 2;  // A sin(π/2) = A: a constant load torque
  SimulationOptions o = grid(2.0, 500);
  o.integrator.rel_tol = 1e-11;
  o.integrator.abs_tol = 1e-13;
  const Trajectory tr = simulate(d, o);
  const double wn = std::sqrt(d.stiffness / d.load_inertia);
  double max_err = 0;
  for (phm::Index k = 0; k < tr.t.size(); ++k)
    max_err = std::max(max_err, std::abs(tr.phi[k] - 0.01 / d.stiffness * (1 - std::cos(wn * tr.t[k]))));
  CHECK(max_err < 1e-12);  // amplitude 2e-4 rad, rtol 1e-11
  CHECK(tr.motor_phi.cwiseAbs().maxCoeff() == 0.0);
  CHECK(tr.stats.events == 0);
}

TEST_CASE("simulate: frictionless two-inertia drivetrain follows the modal solution", "[dynamics][unit]") {
  Drivetrain d;
  d.damping = 0;
  d.friction.tau_pos = {{0.0, 0.0}};  // no friction: only the (harmless) zero-speed events remain
  d.drive.kind = DriveKind::constant;
  d.drive.constant = 0.1;
  SimulationOptions o = grid(1.0, 1000);
  o.integrator.rel_tol = 1e-11;
  o.integrator.abs_tol = 1e-13;
  const Trajectory tr = simulate(d, o);
  REQUIRE(tr.stats.status == Status::ok);
  const double jm = d.motor_inertia, jl = d.load_inertia, c = d.stiffness, tau = 0.1;
  const double wn = std::sqrt(c * (jm + jl) / (jm * jl));
  double max_err = 0;
  for (phm::Index k = 0; k < tr.t.size(); ++k) {
    const double t = tr.t[k];
    const double q = tau / (jm * wn * wn) * (1 - std::cos(wn * t));  // φm − φL
    const double load_alpha = c * q / jl;
    max_err = std::max(max_err, std::abs(tr.alpha[k] - load_alpha));
  }
  CHECK(max_err < 1e-7);  // α up to ~10 rad/s², rtol 1e-11
}

TEST_CASE("simulate: a torque step at a known kink breaks the bearing loose exactly there", "[dynamics][unit]") {
  Drivetrain d = rigid(0.5, 0.5, 0.5);
  d.drive.kind = DriveKind::custom;
  d.drive.custom = [](double t) { return t < 0.5 ? 0.0 : 0.8; };
  d.drive.custom_kinks = {0.5};
  const Trajectory tr = simulate(d, grid(1.0, 100));
  REQUIRE(tr.events.size() == 1);
  CHECK(tr.events[0].time == 0.5);
  CHECK(tr.events[0].to == FrictionMode::forward);
  for (phm::Index k = 0; k < tr.t.size(); ++k) {
    const double t = tr.t[k];
    const double w = t < 0.5 ? 0.0 : 0.3 * (t - 0.5);  // (0.8 − 0.5)/J, J = 1
    CHECK_THAT(tr.omega[k], IsClose(w, {.abs = 1e-12}));
  }
}

TEST_CASE("simulate: nperiod and start time of the trapezoid are honoured by the kinks", "[dynamics][unit]") {
  Trapezoid<double> tr{1.0, 0.1, 0.2, 0.1, 1.0, 2, 0.0, 0.5};
  std::vector<double> kinks;
  for (double t = -1; (t = tr.next_kink(t)) < 10;) kinks.push_back(t);
  const std::vector<double> expected = {0.5, 0.6, 0.8, 0.9, 1.5, 1.6, 1.8, 1.9, 2.5};
  REQUIRE(kinks.size() == expected.size());
  for (std::size_t i = 0; i < kinks.size(); ++i) CHECK_THAT(kinks[i], IsClose(expected[i], {.abs = 1e-15}));
}
