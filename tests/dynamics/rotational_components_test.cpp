// Components of phm::dynamics::rotational against closed forms.
#include <catch2/catch.hpp>

#include <phm/dynamics.hpp>

#include <cmath>
#include <numbers>

#include "support/tolerance.hpp"

using phm::test::IsClose;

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
  CHECK_THAT(r.events[0].time, IsClose(t0, {.abs = 1e-12, .rel = 0}));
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

TEST_CASE("rotational: elasto-backlash transmits nothing inside the gap", "[dynamics][rotational]") {
  // A free inertia with initial speed inside a gap of width b: it coasts (no torque) until
  // |φ_rel| reaches b/2 at t = (b/2)/w0, then the spring acts.
  rot::Model m;
  auto fixed = m.add(rot::Fixed{.name = "fixed"});
  auto eb = m.add(rot::ElastoBacklash{.name = "eb", .c = 1e3, .d = 1, .b = 0.2});
  auto j = m.add(rot::Inertia{.name = "j", .J = 0.5, .w0 = 1.0});
  m.connect(fixed.flange(), eb.a);
  m.connect(eb.b, j.a);
  const rot::Result r = rot::simulate(m, tight(0.2));
  const phm::Vector tau = r.column("eb.tau"), w = r.column("j.w");
  for (phm::Index k = 0; k < r.t.size(); ++k) {
    if (r.t[k] < 0.0999) {
      CHECK(tau[k] == 0.0);
      CHECK(w[k] == 1.0);
    }
    if (r.t[k] > 0.1005 && r.t[k] < 0.15) CHECK(tau[k] > 0.0);  // in contact for about half a period π·√(J/c) = 0.07 s
  }
}

TEST_CASE("rotational: clutch engagement time of a constant-torque clutch", "[dynamics][rotational]") {
  // J1 (w0 = 10) and J2 (at rest) coupled by a clutch of sliding torque T = µ·fn: the relative
  // speed falls at T(1/J1 + 1/J2) and locks at t* = 10 / (T (1/J1 + 1/J2)); both then turn at the
  // momentum-conserving speed J1·10/(J1 + J2).
  rot::Model m;
  auto j1 = m.add(rot::Inertia{.name = "j1", .J = 2, .w0 = 10});
  auto c = m.add(rot::Clutch{.name = "clutch", .mu_pos = {{0.0, 0.4}}, .fn_max = 10, .f_normalized = 1.0});
  auto j2 = m.add(rot::Inertia{.name = "j2", .J = 3});
  m.connect(j1.b, c.a);
  m.connect(c.b, j2.a);
  const rot::Result r = rot::simulate(m, tight(5.0, 100));
  const double torque = 4, t_lock = 10 / (torque * (0.5 + 1.0 / 3));
  REQUIRE(r.events.size() == 1);
  CHECK_THAT(r.events[0].time, IsClose(t_lock, {.abs = 1e-10, .rel = 0}));
  CHECK(r.events[0].to == FrictionMode::stuck);
  CHECK(std::abs(r.column("j2.w")[r.t.size() - 1] - 20.0 / 5) <= 1e-10);
}

TEST_CASE("rotational: a one-way clutch locks against negative torque and frees forward", "[dynamics][rotational]") {
  // inertiaIn drives inertiaOut through a disengaged one-way clutch (fn = 0): a forward torque on
  // the output lets it overrun (w_rel > 0), a backward torque on the output locks both together.
  for (const double sign : {1.0, -1.0}) {
    rot::Model m;
    auto in = m.add(rot::Inertia{.name = "in", .J = 1});
    auto owc = m.add(rot::OneWayClutch{.name = "owc", .fn_max = 1, .f_normalized = 0.0});
    auto out = m.add(rot::Inertia{.name = "out", .J = 1});
    auto src = m.add(rot::Torque{.name = "torque", .tau = sign * 1.0});
    m.connect(in.b, owc.a);
    m.connect(owc.b, out.a);
    m.connect(src.flange(), out.b);
    const rot::Result r = rot::simulate(m, tight(1.0, 10));
    const double w_in = r.column("in.w")[10], w_out = r.column("out.w")[10];
    if (sign > 0) {  // overrunning: the input stays at rest
      CHECK(std::abs(w_in) <= 1e-12);
      CHECK(std::abs(w_out - 1.0) <= 1e-9);
    } else {  // locked: both accelerate at −1/2
      CHECK(std::abs(w_in + 0.5) <= 1e-9);
      CHECK(std::abs(w_out + 0.5) <= 1e-9);
    }
  }
}

TEST_CASE("rotational: bad models are refused with the component named", "[dynamics][rotational][errors]") {
  auto message = [](const rot::Model& m) {
    try {
      m.validate();
    } catch (const phm::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  {
    rot::Model m;
    m.add(rot::Inertia{.name = "heavy", .J = -1});
    CHECK_THAT(message(m), Catch::Contains("heavy.J") && Catch::Contains("-1"));
  }
  {
    rot::Model m;
    auto a = m.add(rot::Inertia{.name = "a"});
    auto g = m.add(rot::IdealGear{.name = "box", .ratio = 0});
    auto b = m.add(rot::Inertia{.name = "b"});
    m.connect(a.b, g.a);
    m.connect(g.b, b.a);
    CHECK_THAT(message(m), Catch::Contains("box.ratio"));
  }
  {
    rot::Model m;
    auto f = m.add(rot::Fixed{.name = "f"});
    auto eb = m.add(rot::ElastoBacklash{.name = "gap", .c = 1, .b = -0.1});
    auto j = m.add(rot::Inertia{.name = "j"});
    m.connect(f.flange(), eb.a);
    m.connect(eb.b, j.a);
    CHECK_THAT(message(m), Catch::Contains("gap.b"));
  }
  {
    rot::Model m;
    auto j = m.add(rot::Inertia{.name = "j"});
    auto s = m.add(rot::Spring{.name = "dangling", .c = 1});
    m.connect(j.b, s.a);
    CHECK_THAT(message(m), Catch::Contains("dangling.flange_b") && Catch::Contains("not connected"));
  }
  {
    rot::Model m;
    auto f1 = m.add(rot::Fixed{.name = "left"});
    auto f2 = m.add(rot::Fixed{.name = "right"});
    m.connect(f1.flange(), f2.flange());
    CHECK_THAT(message(m), Catch::Contains("left") && Catch::Contains("right") && Catch::Contains("two Fixed"));
  }
  {
    rot::Model m;  // two housings locked against each other through a gear
    auto f1 = m.add(rot::Fixed{.name = "left"});
    auto g = m.add(rot::IdealGear{.name = "locked_gear", .ratio = 2});
    auto f2 = m.add(rot::Fixed{.name = "right"});
    m.connect(f1.flange(), g.a);
    m.connect(g.b, f2.flange());
    CHECK_THAT(message(m), Catch::Contains("locked_gear") && Catch::Contains("over-determined"));
  }
}

namespace {
/// Contract run over every force element type: in a rig (inertia — element — inertia/housing)
/// with random states, (1) the torques it applies sum to zero over its ports (no net torque from
/// an internal element; sources: reaction on the support), (2) for passive elements the power it
/// delivers plus the rate of its stored energy is <= 0 (finite differences), (3) it is
/// reproducible (same inputs, same outputs).
template <class E>
void force_contract(const E& element, bool passive) {
  CAPTURE(element.name);
  static_assert(rot::ForceElement<E>);
  constexpr std::size_t ports = E::port_names.size();
  std::array<double, ports> phi{}, w{}, tq{}, tq2{};
  std::vector<double> z(0), dz(0);
  phm::Rng rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    for (std::size_t p = 0; p < ports; ++p) {
      phi[p] = 0.3 * phm::standard_normal(rng);
      w[p] = 2 * phm::standard_normal(rng);
    }
    const double t = phm::uniform01(rng);
    rot::ForceContext c{t, phi, w, z, tq, dz};
    const double tau = element.evaluate(c);
    rot::ForceContext c2{t, phi, w, z, tq2, dz};
    CHECK(element.evaluate(c2) == tau);
    double sum = 0, power = 0;
    for (std::size_t p = 0; p < ports; ++p) {
      sum += tq[p];
      power += tq[p] * w[p];
    }
    CHECK(std::abs(sum) <= 1e-9 * (1 + std::abs(tau)));
    if (passive) {
      double rate = 0;
      if constexpr (requires { element.stored_energy(c); }) {
        const double h = 1e-7;
        std::array<double, ports> ahead = phi;
        for (std::size_t p = 0; p < ports; ++p) ahead[p] += h * w[p];
        rot::ForceContext ca{t, ahead, w, z, tq2, dz};
        rate = (element.stored_energy(ca) - element.stored_energy(c)) / h;
      }
      CHECK(power + rate <= 1e-4 * (1 + std::abs(power)));
    }
  }
}
}  // namespace

TEST_CASE("rotational: contract of every force element type", "[dynamics][rotational][contract]") {
  force_contract(rot::Spring{.name = "spring", .c = 50, .phi_rel0 = 0.1}, true);
  force_contract(rot::Damper{.name = "damper", .d = 0.3}, true);
  force_contract(rot::SpringDamper{.name = "sd", .c = 50, .d = 0.3, .phi_rel0 = -0.05}, true);
  force_contract(rot::ElastoBacklash{.name = "eb", .c = 50, .d = 0.3, .b = 0.2}, true);
  force_contract(rot::Torque{.name = "torque", .tau = Sine<double>{2.0, 3.0, 0.0, 0.0, 0.0}}, false);
  force_contract(rot::QuadraticSpeedDependentTorque{.name = "quadratic", .tau_nominal = -5, .w_nominal = 2}, false);
}
