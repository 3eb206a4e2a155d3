// The full drivetrain: energy balance, convergence, stick-slip invariants, SciPy reference.
#include <catch2/catch.hpp>

#include <phm/dynamics.hpp>
#include <phm/io.hpp>

#include <cmath>

#include "support/tolerance.hpp"

using phm::test::IsClose;

using namespace phm::dynamics;

namespace {
Drivetrain mode_drivetrain(const char* name) { return apply_mode(Drivetrain{}, find_mode(paper_modes(), name)); }
SimulationOptions opts(double duration, double fs = 1000) {
  SimulationOptions o;
  o.duration = duration;
  o.sample_rate = fs;
  return o;
}
}  // namespace

TEST_CASE("simulate: energy balance of the full drivetrain holds to integrator tolerance", "[dynamics][property]") {
  const Drivetrain d = mode_drivetrain("M9");
  SimulationOptions o = opts(5.0);
  o.integrator.track_energy = true;
  const Trajectory tr = simulate(d, o);
  REQUIRE(tr.stats.status == Status::ok);
  double max_residual = 0, max_work = 0;
  for (phm::Index k = 0; k < tr.t.size(); ++k) {
    const double kinetic = 0.5 * d.motor_inertia * tr.motor_omega[k] * tr.motor_omega[k] +
                           0.5 * d.load_inertia * tr.omega[k] * tr.omega[k];
    const double q = tr.motor_phi[k] - tr.phi[k];
    const double spring = 0.5 * d.stiffness * q * q;
    const double residual = tr.work[k] - (kinetic + spring + tr.friction_loss[k] + tr.damper_loss[k]);
    max_residual = std::max(max_residual, std::abs(residual));
    max_work = std::max(max_work, std::abs(tr.work[k]));
  }
  INFO("max residual " << max_residual << " J, max work " << max_work << " J");
  CHECK(max_work > 1e-2);                      // the test is not vacuous
  CHECK(max_residual < 1e-8 * max_work + 1e-12);  // rtol 1e-8 per step, errors do not accumulate much
  // Dissipation is positive
  CHECK(tr.friction_loss[tr.t.size() - 1] > 0);
  CHECK(tr.damper_loss[tr.t.size() - 1] > 0);
}

TEST_CASE("simulate: sampled alpha converges as the tolerance tightens", "[dynamics][property]") {
  const Drivetrain d = mode_drivetrain("M9");
  auto run = [&](double rtol) {
    SimulationOptions o = opts(4.0);
    o.integrator.rel_tol = rtol;
    o.integrator.abs_tol = rtol * 1e-2;
    return simulate(d, o);
  };
  const Trajectory ref = run(1e-12);
  double previous = 1e300;
  for (const double rtol : {1e-6, 1e-8, 1e-10}) {
    const Trajectory tr = run(rtol);
    REQUIRE(tr.events.size() == ref.events.size());
    const double err = (tr.alpha - ref.alpha).cwiseAbs().maxCoeff();
    double ev_err = 0;
    for (std::size_t i = 0; i < tr.events.size(); ++i) ev_err = std::max(ev_err, std::abs(tr.events[i].time - ref.events[i].time));
    INFO("rtol " << rtol << ": max |d alpha| " << err << " rad/s^2, max |d t_event| " << ev_err << " s");
    CHECK(err < previous);
    CHECK(err < rtol * 100);  // measured 4–30 × rtol (α ~ 10 rad/s²)
    CHECK(ev_err < rtol);     // measured 0.05–0.3 × rtol
    previous = err;
  }
  CHECK(previous < 1e-6);  // default-like tolerance already agrees to 1e-6 rad/s²
}

TEST_CASE("simulate: stuck phases hold the motor exactly and respect the breakaway torque", "[dynamics][property]") {
  const Drivetrain d = mode_drivetrain("M4");
  const Trajectory tr = simulate(d, opts(4.0));
  int stuck = 0;
  for (phm::Index k = 0; k < tr.t.size(); ++k) {
    if (tr.friction_mode[k] == 0) {
      ++stuck;
      CHECK(tr.motor_omega[k] == 0.0);
      CHECK(tr.motor_alpha[k] == 0.0);
      CHECK(std::abs(tr.friction_torque[k]) <= 0.042 * (1 + 1e-9));
    } else {
      // sliding: friction opposes the motion with the Coulomb torque
      CHECK(tr.friction_torque[k] == Approx(0.042 * tr.friction_mode[k]).epsilon(1e-14));
      CHECK(tr.motor_omega[k] * tr.friction_mode[k] >= 0.0);
    }
  }
  CHECK(stuck > 100);  // about 10 % of the time stuck
  // Events alternate consistently: each switch starts in the mode the previous one ended in.
  for (std::size_t i = 1; i < tr.events.size(); ++i) CHECK(tr.events[i].from == tr.events[i - 1].to);
  // The torsional mode (40.6 Hz) is resolved: 4 kinks per 0.4 s period were hit exactly.
  CHECK(tr.stats.time_events == 39);
}

TEST_CASE("simulate: mode M9 agrees with an independent SciPy DOP853 solution", "[dynamics][reference]") {
  // tests/data/dynamics/generate_reference.py: solve_ivp(DOP853, rtol 1e-12, atol 1e-14) with events.
  const auto ref = phm::io::read_csv(std::string(PHM_TEST_DATA_DIR) + "/dynamics/m9_reference.csv");
  const auto ev = phm::io::read_csv(std::string(PHM_TEST_DATA_DIR) + "/dynamics/m9_events.csv");
  const Trajectory tr = simulate(mode_drivetrain("M9"), opts(4.0));  // default tolerances
  const phm::Vector t = ref.column("t");
  const phm::Vector alpha = ref.column("alpha");
  const phm::Vector omega = ref.column("omega");
  const phm::Vector phi = ref.column("phi");
  const phm::Vector wm = ref.column("motor_omega");
  double ea = 0, ew = 0, ep = 0, em = 0;
  for (phm::Index i = 0; i < t.size(); ++i) {
    const phm::Index k = 10 * i;
    REQUIRE_THAT(tr.t[k], IsClose(t[i], {.abs = 1e-15}));
    ea = std::max(ea, std::abs(tr.alpha[k] - alpha[i]));
    ew = std::max(ew, std::abs(tr.omega[k] - omega[i]));
    ep = std::max(ep, std::abs(tr.phi[k] - phi[i]));
    em = std::max(em, std::abs(tr.motor_omega[k] - wm[i]));
  }
  INFO("max |d alpha| " << ea << ", |d omega| " << ew << ", |d phi| " << ep << ", |d motor omega| " << em);
  CHECK(ea < 1e-6);  // α ~ 10 rad/s²; default rtol 1e-8
  CHECK(ew < 1e-8);
  CHECK(ep < 1e-9);
  CHECK(em < 1e-7);
  REQUIRE(tr.events.size() == static_cast<std::size_t>(ev.rows()));
  const phm::Vector et = ev.column("time");
  const phm::Vector to = ev.column("to");
  for (std::size_t i = 0; i < tr.events.size(); ++i) {
    CHECK_THAT(tr.events[i].time, IsClose(et[static_cast<phm::Index>(i)], {.abs = 1e-8}));
    CHECK(static_cast<int>(tr.events[i].to) == static_cast<int>(to[static_cast<phm::Index>(i)]));
  }
}

TEST_CASE("simulate: the regularized friction law approaches the stick-slip solution", "[dynamics][property]") {
  Drivetrain d = mode_drivetrain("M0");
  const Trajectory exact = simulate(d, opts(1.0));
  d.friction.law = FrictionLaw::regularized;
  double previous = 1e300;
  for (const double eps : {1e-2, 1e-3}) {
    d.friction.regularization_speed = eps;
    const Trajectory tr = simulate(d, opts(1.0));
    REQUIRE(tr.stats.status == Status::ok);
    CHECK(tr.stats.events == 0);
    const double rms = std::sqrt((tr.alpha - exact.alpha).squaredNorm() / static_cast<double>(tr.t.size()));
    const double scale = std::sqrt(exact.alpha.squaredNorm() / static_cast<double>(tr.t.size()));
    INFO("eps " << eps << ": relative RMS error " << rms / scale);
    CHECK(rms < previous);
    CHECK(rms / scale < 3 * eps);  // first order in eps ; measured 1.4–1.7 × eps
    previous = rms;
  }
}

TEST_CASE("simulate: step limits are reported as a status, not thrown", "[dynamics][unit]") {
  SimulationOptions o = opts(2.0);
  o.integrator.max_steps = 100;
  const Trajectory tr = simulate(Drivetrain{}, o);
  CHECK(tr.stats.status == Status::step_limit);
  CHECK(tr.t.size() > 0);
  CHECK(tr.t.size() < 2000);
  CHECK(tr.t[tr.t.size() - 1] <= tr.stats.end_time + 1e-12);
}

TEST_CASE("simulate: a constant bearing schedule reproduces the constant mode", "[dynamics][unit]") {
  Mode m = find_mode(paper_modes(), "M3");
  const Trajectory a = simulate(apply_mode(Drivetrain{}, m), opts(2.0));
  m.bearing_tau_schedule = {{0.0, 0.039}, {10.0, 0.039}};
  const Trajectory b = simulate(apply_mode(Drivetrain{}, m), opts(2.0));
  CHECK((a.alpha - b.alpha).cwiseAbs().maxCoeff() < 1e-9);  // only the kink at 10 s (not reached) differs
  // A growing schedule increases the stuck fraction
  m.bearing_tau_schedule = {{0.0, 0.03}, {20.0, 0.09}};
  const Trajectory c = simulate(apply_mode(Drivetrain{}, m), opts(20.0));
  const auto stuck_in = [&](phm::Index from, phm::Index to) {
    int n = 0;
    for (phm::Index k = from; k < to; ++k) n += c.friction_mode[k] == 0;
    return n;
  };
  CHECK(stuck_in(16000, 20000) > stuck_in(0, 4000));
}

TEST_CASE("simulate: the fixed-step mode agrees with the adaptive one", "[dynamics][property]") {
  const Drivetrain d = mode_drivetrain("M9");
  SimulationOptions tight = opts(4.0);
  tight.integrator.rel_tol = 1e-12;
  tight.integrator.abs_tol = 1e-14;
  const Trajectory ref = simulate(d, tight);
  const Trajectory adaptive = simulate(d, opts(4.0));
  const double adaptive_err = (adaptive.alpha - ref.alpha).cwiseAbs().maxCoeff();
  double previous = 1e300;
  for (const double h : {2e-3, 1e-3, 5e-4}) {
    SimulationOptions o = opts(4.0);
    o.integrator.fixed_step = h;
    const Trajectory tr = simulate(d, o);
    REQUIRE(tr.stats.status == Status::ok);
    REQUIRE(tr.events.size() == ref.events.size());
    const double err = (tr.alpha - ref.alpha).cwiseAbs().maxCoeff();
    INFO("h " << h << ": max |d alpha| " << err << " rad/s^2 (adaptive default " << adaptive_err << "), steps "
              << tr.stats.steps << " vs adaptive " << adaptive.stats.steps);
    CHECK(err < previous / 8);  // 4th/5th order: halving h gains > 8x
    previous = err;
  }
  CHECK(previous < 1e-5);  // h = 0.5 ms: α (~10 rad/s²) within 1e-5 rad/s² of the rtol-1e-12 solution
}
