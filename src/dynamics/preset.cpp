// The drivetrain preset assembled from rotational components (include/phm/dynamics/preset.hpp).
#include <phm/dynamics/preset.hpp>

namespace phm::dynamics::rotational {

Model drivetrain_model(const Drivetrain& d) {
  validate(d);
  const char* where = "phm::dynamics::rotational::drivetrain_model";
  PHM_CHECK(!d.rigid, where, "the rigid variant is not expressed as components");
  PHM_CHECK(d.friction.law == FrictionLaw::stick_slip, where, "only the stick_slip friction law is a component");
  PHM_CHECK(d.disturbance.kind != DisturbanceKind::custom, where, "a state-dependent custom disturbance is not a signal");
  Model m;
  const Drive drive = d.drive;
  Signal drive_signal([drive](double t) { return drive(t); }, {});
  drive_signal.next_kink = [drive](double after) { return drive.next_kink(after); };  // trapezoid corners
  auto source = m.add(Torque{.name = "drive", .tau = drive_signal});
  auto motor = m.add(Inertia{.name = "motor", .J = d.motor_inertia});
  const dynamics::BearingFriction f = d.friction;
  Brake bearing{.name = "bearing", .mu_pos = f.tau_pos, .peak = f.peak, .cgeo = 1, .fn_max = 1,
                .f_normalized = Signal([f](double t) { return f.scale(t); }, {})};
  bearing.f_normalized.next_kink = [f](double after) { return time_table_next_kink(f.tau_scale, after); };
  auto brake = m.add(bearing);
  auto sd = m.add(SpringDamper{.name = "spring_damper", .c = d.stiffness, .d = d.damping, .phi_rel0 = -d.spring_offset});
  auto load = m.add(Inertia{.name = "load", .J = d.load_inertia});
  const Drivetrain copy = d;
  Signal disturbance_signal([copy](double t) { return copy.disturbance_torque(t, DrivetrainState{}); }, {});
  disturbance_signal.next_kink = [copy](double after) { return copy.disturbance.next_kink(after); };
  auto disturbance = m.add(Torque{.name = "disturbance", .tau = disturbance_signal});
  auto housing = m.add(Fixed{.name = "housing"});
  m.connect(source.flange(), motor.a);
  m.connect(motor.b, brake.a);
  m.connect(brake.support, housing.flange());
  m.connect(motor.b, sd.a);
  m.connect(sd.b, load.a);
  m.connect(disturbance.flange(), load.b);
  return m;
}

}  // namespace phm::dynamics::rotational
