// LossyGear (MSL Components.LossyGear) against closed forms: the mesh efficiency in both
// power-flow directions, a gear that stays stuck while the driving torque is below the loss,
// and the breakaway above it; bad parameters name the component and key.
#include <catch2/catch.hpp>

#include <phm/dynamics.hpp>

#include <cmath>
#include <string>

namespace rot = phm::dynamics::rotational;
using phm::dynamics::Status;

namespace {

/// Inertia J1 (torque tau1) — LossyGear (housing support) — inertia J2 (torque tau2).
rot::Model two_inertias(const rot::LossyGear& gear, double j1, double j2, double tau1, double tau2) {
  rot::Model m;
  auto in = m.add(rot::Inertia{.name = "in", .J = j1});
  auto g = m.add(gear);
  auto out = m.add(rot::Inertia{.name = "out", .J = j2});
  auto t1 = m.add(rot::Torque{.name = "t1", .tau = tau1});
  auto t2 = m.add(rot::Torque{.name = "t2", .tau = tau2});
  m.connect(t1.flange(), in.a);
  m.connect(in.b, g.a);
  m.connect(g.b, out.a);
  m.connect(t2.flange(), out.b);
  return m;
}

double max_abs_diff(const phm::Vector& a, const phm::Vector& b) { return (a - b).cwiseAbs().maxCoeff(); }

}  // namespace

TEST_CASE("LossyGear: flange_a driving transmits eta1 of the power", "[dynamics][lossy]") {
  // J1 ω̇1 = τ − τ_a and (J2 / i) ω̇1 = i·η1·τ_a, so ω̇1 = τ / (J1 + J2 / (i² η1)).
  const double i = 4, eta1 = 0.8, j1 = 0.5, j2 = 3, tau = 2;
  const rot::Model m = two_inertias({.name = "gear", .ratio = i, .eta1 = eta1, .eta2 = 0.6}, j1, j2, tau, 0);
  const rot::Result r = rot::simulate(m, {.duration = 1, .sample_rate = 100});
  REQUIRE(r.status == Status::ok);
  const double a1 = tau / (j1 + j2 / (i * i * eta1));
  CHECK(max_abs_diff(r.column("in.w"), a1 * r.t) <= 1e-12);
  CHECK(max_abs_diff(r.column("out.w"), a1 / i * r.t) <= 1e-12);
  // Power into the gear τ_a·ω_a; out of it η1 of that: loss = (1 − η1)·τ_a.
  const double tau_a = tau - j1 * a1;
  CHECK(std::abs(r.column("gear.tau")[50] - tau_a) <= 1e-12);
  CHECK(std::abs(r.column("gear.tau_loss")[50] - (1 - eta1) * tau_a) <= 1e-12);
  CHECK(r.column("gear.mode")[50] == 1.0);
}

TEST_CASE("LossyGear: flange_b driving transmits eta2 of the power", "[dynamics][lossy]") {
  // Torque on the output, the input free: τ_a < 0, k = 1/η2, so −τ_a = J1 ω̇1 and
  // (J2 / i) ω̇1 = τ2 + i·τ_a/η2, hence ω̇1 = τ2 / (J2 / i + i J1 / η2).
  const double i = 4, eta2 = 0.6, j1 = 0.5, j2 = 3, tau2 = 5;
  const rot::Model m = two_inertias({.name = "gear", .ratio = i, .eta1 = 0.8, .eta2 = eta2}, j1, j2, 0, tau2);
  const rot::Result r = rot::simulate(m, {.duration = 1, .sample_rate = 100});
  REQUIRE(r.status == Status::ok);
  const double a1 = tau2 / (j2 / i + i * j1 / eta2);
  CHECK(max_abs_diff(r.column("in.w"), a1 * r.t) <= 1e-12);
  // The input shaft receives −τ_a·ω_a = η2 × the power the output shaft puts in, −(i τ_a/η2)·ω_b.
  const double tau_a = -j1 * a1;
  CHECK(std::abs(r.column("gear.tau")[50] - tau_a) <= 1e-12);
  CHECK(std::abs(r.column("gear.tau_loss")[50] - (1 - 1 / eta2) * tau_a) <= 1e-12);
  CHECK(r.column("gear.mode")[50] == 1.0);
}

TEST_CASE("LossyGear: stuck while the driving torque is below the loss, rolling above", "[dynamics][lossy]") {
  // η1 = η2 = 0.9, τ_bf1 = τ_bf2 = 0.2: the stuck gear carries tau_loss = τ up to
  // tauLossMax = (1 − η1)τ + τ_bf1, i.e. it stays stuck for τ <= 0.2 / 0.9 = 0.2222 N·m.
  const rot::LossyGear gear{.name = "gear", .ratio = 3, .eta1 = 0.9, .eta2 = 0.9, .tau_bf1 = 0.2, .tau_bf2 = 0.2};
  const double j1 = 0.5, j2 = 2;
  {
    const rot::Result r = rot::simulate(two_inertias(gear, j1, j2, 0.22, 0), {.duration = 1, .sample_rate = 100});
    REQUIRE(r.status == Status::ok);
    CHECK(r.column("in.w").cwiseAbs().maxCoeff() == 0.0);
    CHECK(r.column("gear.mode").cwiseAbs().maxCoeff() == 0.0);
    CHECK(std::abs(r.column("gear.tau_loss")[10] - 0.22) <= 1e-12);
  }
  {
    // Rolling: τ_a (i η1 + J2 / (i J1)) = J2 τ / (i J1) + i τ_bf1 and J1 ω̇1 = τ − τ_a.
    const double i = 3, tau = 0.25;
    const rot::Result r = rot::simulate(two_inertias(gear, j1, j2, tau, 0), {.duration = 1, .sample_rate = 100});
    REQUIRE(r.status == Status::ok);
    const double tau_a = (j2 * tau / (i * j1) + i * 0.2) / (i * 0.9 + j2 / (i * j1));
    CHECK(max_abs_diff(r.column("in.w"), (tau - tau_a) / j1 * r.t) <= 1e-12);
    CHECK(r.column("gear.mode")[50] == 1.0);
  }
  {
    // A load on the output below its bearing friction (|τ2| / i <= τ_bf2) cannot back-drive it.
    const rot::Result r = rot::simulate(two_inertias(gear, j1, j2, 0, -0.55), {.duration = 1, .sample_rate = 100});
    REQUIRE(r.status == Status::ok);
    CHECK(r.column("out.w").cwiseAbs().maxCoeff() == 0.0);
  }
}

TEST_CASE("LossyGear: an ideal loss table behaves as IdealGear", "[dynamics][lossy]") {
  const rot::Result r = rot::simulate(two_inertias({.name = "gear", .ratio = 2}, 1, 1, 1, 0), {.duration = 1, .sample_rate = 10});
  REQUIRE(r.status == Status::ok);
  CHECK(max_abs_diff(r.column("in.w"), 1.0 / (1 + 1.0 / 4) * r.t) <= 1e-12);
  CHECK(r.events.empty());
}

TEST_CASE("LossyGear: bad parameters name the component and key", "[dynamics][lossy]") {
  auto message = [](const rot::LossyGear& g) {
    try {
      two_inertias(g, 1, 1, 1, 0).validate();
    } catch (const phm::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(message({.name = "g1", .ratio = 0}), Catch::Contains("g1.ratio"));
  CHECK_THAT(message({.name = "g2", .eta1 = 0}), Catch::Contains("g2.eta1"));
  CHECK_THAT(message({.name = "g3", .eta2 = 1.5}), Catch::Contains("g3.eta2"));
  CHECK_THAT(message({.name = "g4", .tau_bf1 = -1}), Catch::Contains("g4.tau_bf1"));
}
