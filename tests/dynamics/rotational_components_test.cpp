// Components of phm::dynamics::rotational against closed forms.
#include <catch2/catch.hpp>

#include <phm/dynamics.hpp>

#include <cmath>
#include <numbers>

using namespace phm::dynamics;
namespace rot = phm::dynamics::rotational;

namespace {
rot::Options tight(double duration, double fs = 1000) {
  rot::Options o;
  o.duration = duration;
  o.sample_rate = fs;
  o.rel_tol = 1e-12;
  o.abs_tol = 1e-14;
  return o;
}
double max_abs_diff(const phm::Vector& a, const phm::Vector& b) { return (a - b).cwiseAbs().maxCoeff(); }
}  // namespace

TEST_CASE("rotational: a torque on two inertias through a free ideal gear", "[dynamics][rotational]") {
  // J1 ω̇1 = τ − λ, J2 ω̇2 = ratio·λ, ω1 = ratio·ω2  =>  ω̇1 = τ / (J1 + J2/ratio²).
  rot::Model m;
  const double ratio = 4, j1 = 0.1, j2 = 2, tau = 3;
  auto src = m.add(rot::Torque{.name = "torque", .tau = tau});
  auto in1 = m.add(rot::Inertia{.name = "j1", .J = j1});
  auto gear = m.add(rot::IdealGear{.name = "gear", .ratio = ratio});
  auto in2 = m.add(rot::Inertia{.name = "j2", .J = j2});
  m.connect(src.flange(), in1.a);
  m.connect(in1.b, gear.a);
  m.connect(gear.b, in2.a);
  const rot::Result r = rot::simulate(m, tight(1.0, 100));
  REQUIRE(r.status == Status::ok);
  const double a1 = tau / (j1 + j2 / (ratio * ratio));
  const phm::Vector t = r.t;
  CHECK(max_abs_diff(r.column("j1.w"), a1 * t) <= 1e-12);
  CHECK(max_abs_diff(r.column("j2.w"), a1 / ratio * t) <= 1e-12);
  CHECK(std::abs(r.column("j1.a")[50] - a1) <= 1e-12);
}

TEST_CASE("rotational: sine-driven inertia with Coulomb bearing friction (MSL TestFriction closed form)",
          "[dynamics][rotational]") {
  rot::Model m;
  auto src = m.add(rot::Torque{.name = "torque", .tau = Sine<double>{10.0, 1.0, 0.0, 0.0, 0.0}});
  auto j = m.add(rot::Inertia{.name = "j", .J = 1});
  auto b = m.add(rot::BearingFriction{.name = "bearing", .tau_pos = {{0.0, 1.0}}});
  m.connect(src.flange(), j.a);
  m.connect(j.b, b.a);
  const rot::Result r = rot::simulate(m, tight(1.1));
  REQUIRE(r.status == Status::ok);
  REQUIRE(r.events.size() >= 2);
  const double t0 = std::asin(0.1) / (2 * std::numbers::pi);
  CHECK(r.events[0].time == Approx(t0).epsilon(0).margin(1e-12));
  CHECK(r.events[0].to == FrictionMode::forward);
  // Forward sliding: ω = 10(cos 2πt0 − cos 2πt)/2π − (t − t0) until ω = 0.
  const phm::Vector w = r.column("j.w");
  for (phm::Index k = 0; k < r.t.size(); ++k) {
    const double t = r.t[k];
    if (t <= t0 || t > 0.8) continue;
    const double ref = 10 * (std::cos(2 * std::numbers::pi * t0) - std::cos(2 * std::numbers::pi * t)) / (2 * std::numbers::pi) - (t - t0);
    CHECK(std::abs(w[k] - ref) <= 1e-10);
  }
}

TEST_CASE("rotational: the drivetrain preset from components reproduces simulate(Drivetrain) for M9",
          "[dynamics][rotational]") {
  const Drivetrain d = apply_mode(Drivetrain{}, find_mode(paper_modes(), "M9"));
  SimulationOptions so;
  so.duration = 6;
  so.integrator.rel_tol = 1e-11;
  so.integrator.abs_tol = 1e-13;
  const Trajectory ref = simulate(d, so);
  rot::Options o;
  o.duration = 6 - 1e-3;  // the same grid: 6000 samples
  o.rel_tol = 1e-11;
  o.abs_tol = 1e-13;
  o.max_step = 1e-3;
  const rot::Result r = rot::simulate(rot::drivetrain_model(d), o);
  REQUIRE(r.status == Status::ok);
  REQUIRE(r.t.size() == ref.t.size());
  const double alpha_range = ref.alpha.maxCoeff() - ref.alpha.minCoeff();
  CHECK(max_abs_diff(r.column("load.a"), ref.alpha) <= 1e-6 * alpha_range);
  CHECK(max_abs_diff(r.column("motor.w"), ref.motor_omega) <= 1e-8);
  CHECK(max_abs_diff(r.column("load.phi"), ref.phi) <= 1e-9);
  std::size_t switches = 0;
  for (const auto& e : r.events) switches += e.from != FrictionMode::stuck || e.to != FrictionMode::stuck ? 1 : 0;
  CHECK(switches >= ref.events.size());  // stuck entries and exits are separate events here
}
