// The drivetrain of docs/dynamics.md §2 assembled by hand from rotational components in another
// topology than the preset (rot::drivetrain_model): the motor and the load each split into two
// rigidly connected inertias, the spring-damper split into a parallel Spring and Damper attached at
// different flanges, the drive, bearing and disturbance on other flanges. The component simulator
// solves it through its node/constraint formulation (rotational.hpp), not the four-state equations
// of simulate(Drivetrain); the two must agree on mode M9 (stick-slip and a growing disturbance).
#include <catch2/catch.hpp>

#include <phm/dynamics.hpp>

using namespace phm::dynamics;
namespace rot = phm::dynamics::rotational;

namespace {

rot::Model split_topology(const Drivetrain& d) {
  rot::Model m;
  const Drive drive = d.drive;
  rot::Signal drive_signal([drive](double t) { return drive(t); }, {});
  drive_signal.next_kink = [drive](double after) { return drive.next_kink(after); };
  const BearingFriction f = d.friction;
  rot::Brake bearing{.name = "bearing", .mu_pos = f.tau_pos, .peak = f.peak, .cgeo = 1, .fn_max = 1,
                     .f_normalized = rot::Signal([f](double t) { return f.scale(t); }, {})};
  bearing.f_normalized.next_kink = [f](double after) { return time_table_next_kink(f.tau_scale, after); };
  const Drivetrain copy = d;
  rot::Signal disturbance_signal([copy](double t) { return copy.disturbance_torque(t, DrivetrainState{}); }, {});
  disturbance_signal.next_kink = [copy](double after) { return copy.disturbance.next_kink(after); };

  auto motor_1 = m.add(rot::Inertia{.name = "motor_1", .J = d.motor_inertia / 3});
  auto motor_2 = m.add(rot::Inertia{.name = "motor_2", .J = 2 * d.motor_inertia / 3});
  auto load_1 = m.add(rot::Inertia{.name = "load_1", .J = 0.25 * d.load_inertia});
  auto load_2 = m.add(rot::Inertia{.name = "load_2", .J = 0.75 * d.load_inertia});
  auto source = m.add(rot::Torque{.name = "drive", .tau = drive_signal});
  auto brake = m.add(bearing);
  auto spring = m.add(rot::Spring{.name = "spring", .c = d.stiffness, .phi_rel0 = -d.spring_offset});
  auto damper = m.add(rot::Damper{.name = "damper", .d = d.damping});
  auto disturbance = m.add(rot::Torque{.name = "disturbance", .tau = disturbance_signal});
  auto housing = m.add(rot::Fixed{.name = "housing"});
  m.connect(motor_1.b, motor_2.a);
  m.connect(load_1.b, load_2.a);
  m.connect(source.flange(), motor_2.b);  // drive on the far motor half
  m.connect(brake.a, motor_1.a);          // bearing on the near one
  m.connect(brake.support, housing.flange());
  m.connect(spring.a, motor_2.b);  // spring from the motor's far end to the load's far end
  m.connect(spring.b, load_2.b);
  m.connect(damper.a, motor_1.a);  // damper between the near ends
  m.connect(damper.b, load_1.a);
  m.connect(disturbance.flange(), load_1.a);
  return m;
}

double max_abs_diff(const phm::Vector& a, const phm::Vector& b) { return (a - b).cwiseAbs().maxCoeff(); }

}  // namespace

TEST_CASE("rotational: the drivetrain in a split topology agrees with the four-state simulate() on M9",
          "[dynamics][reference]") {
  const Drivetrain d = apply_mode(Drivetrain{}, find_mode(paper_modes(), "M9"));
  SimulationOptions so;
  so.duration = 4;  // past t0 = 3 s: the disturbance is on
  so.integrator.rel_tol = 1e-11;
  so.integrator.abs_tol = 1e-13;
  const Trajectory ref = simulate(d, so);
  rot::Options o;
  o.duration = 4 - 1e-3;  // the same grid: 4000 samples
  o.rel_tol = 1e-11;
  o.abs_tol = 1e-13;
  o.max_step = 1e-3;
  const rot::Result r = rot::simulate(split_topology(d), o);
  REQUIRE(r.status == Status::ok);
  REQUIRE(r.t.size() == ref.t.size());
  // The bounds of the preset comparison (rotational_components_test.cpp): both solvers run at
  // rtol 1e-11 and locate the same stick-slip events to 1e-13 s.
  const double alpha_range = ref.alpha.maxCoeff() - ref.alpha.minCoeff();
  CHECK(max_abs_diff(r.column("load_2.a"), ref.alpha) <= 1e-6 * alpha_range);
  CHECK(max_abs_diff(r.column("load_1.a"), r.column("load_2.a")) <= 1e-9 * alpha_range);  // rigid joint
  CHECK(max_abs_diff(r.column("motor_1.w"), ref.motor_omega) <= 1e-8);
  CHECK(max_abs_diff(r.column("motor_2.w"), ref.motor_omega) <= 1e-8);
  CHECK(max_abs_diff(r.column("load_1.phi"), ref.phi) <= 1e-9);
}
