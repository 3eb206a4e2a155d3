// The MSL Rotational examples as component models (parameters from their Modelica sources).
#include <phm/dynamics/msl_examples.hpp>

#include <numbers>

namespace phm::dynamics::rotational::msl {

namespace {
Options experiment(double stop_time, double interval) {
  Options o;
  o.duration = stop_time;
  o.sample_rate = 1.0 / interval;
  return o;
}

/// First and FirstGrounded share everything but the supports of the torque and the gear.
Example first_model(bool grounded) {
  Example e{grounded ? "FirstGrounded" : "First", {}, experiment(1.0, 1e-3), {"inertia2.w", "inertia3.w"}};
  Model& m = e.model;
  auto fixed = m.add(Fixed{.name = "fixed"});
  auto torque = m.add(Torque{.name = "torque", .tau = Sine<double>{10.0, 5.0, 0.0, 0.0, 0.0}});
  auto inertia1 = m.add(Inertia{.name = "inertia1", .J = 0.1});
  auto gear = m.add(IdealGear{.name = "idealGear", .ratio = 10});
  auto inertia2 = m.add(Inertia{.name = "inertia2", .J = 2});
  auto spring = m.add(Spring{.name = "spring", .c = 1e4});
  auto inertia3 = m.add(Inertia{.name = "inertia3", .J = 2});
  auto damper = m.add(Damper{.name = "damper", .d = 10});
  m.connect(inertia1.b, gear.a);
  m.connect(gear.b, inertia2.a);
  m.connect(inertia2.b, spring.a);
  m.connect(spring.b, inertia3.a);
  m.connect(damper.a, inertia2.b);
  m.connect(damper.b, fixed.flange());
  m.connect(torque.flange(), inertia1.a);
  if (!grounded) {  // with grounded elements the unconnected supports are the housing
    m.connect(torque.support, fixed.flange());
    m.connect(gear.support, fixed.flange());
  }
  return e;
}
}  // namespace

Example first() { return first_model(false); }
Example first_grounded() { return first_model(true); }

Example friction() {
  Example e{"Friction", {}, experiment(3.0, 1e-3), {"inertia1.w", "inertia2.w", "inertia3.w", "clutch.tau", "brake.tau"}};
  Model& m = e.model;
  // torque = 200·sin(100 t)·(1 − step(0.5)): the product block of the Modelica model.
  const Signal drive(
      [](double t) { return t < 0.5 ? 200 * std::sin(2 * std::numbers::pi * (50 / std::numbers::pi) * t) : 0.0; },
      std::vector<double>{0.5});
  auto torque = m.add(Torque{.name = "torque", .tau = drive});
  auto inertia3 = m.add(Inertia{.name = "inertia3", .J = 1, .w0 = 100});
  auto clutch = m.add(Clutch{.name = "clutch", .fn_max = 160, .f_normalized = 1.0});
  auto inertia2 = m.add(Inertia{.name = "inertia2", .J = 0.05, .w0 = 90});
  auto spring = m.add(SpringDamper{.name = "spring", .c = 160, .d = 1});
  auto brake = m.add(Brake{.name = "brake", .fn_max = 1600, .f_normalized = Step<double>{1.0, 0.0, 0.5}});
  auto inertia1 = m.add(Inertia{.name = "inertia1", .J = 1, .w0 = 90});
  auto fixed = m.add(Fixed{.name = "fixed"});
  m.connect(torque.flange(), inertia3.a);
  m.connect(inertia3.b, clutch.a);
  m.connect(clutch.b, inertia2.a);
  m.connect(inertia2.b, spring.a);
  m.connect(spring.b, brake.a);
  m.connect(brake.b, inertia1.a);
  m.connect(torque.support, fixed.flange());
  m.connect(brake.support, fixed.flange());
  return e;
}

Example backlash() {
  Example e{"Backlash", {}, experiment(1.0, 1e-3), {"inertia1.w", "inertia2.w", "springDamper.tau", "elastoBacklash.tau"}};
  Model& m = e.model;
  const double pi = std::numbers::pi;
  auto fixed1 = m.add(Fixed{.name = "fixed1"});
  auto sd = m.add(SpringDamper{.name = "springDamper", .c = 20e3, .d = 50});
  auto inertia1 = m.add(Inertia{.name = "inertia1", .J = 5, .phi0 = pi / 2});
  auto fixed2 = m.add(Fixed{.name = "fixed2"});
  auto eb = m.add(ElastoBacklash{.name = "elastoBacklash", .c = 20e3, .d = 50, .b = pi / 4});
  auto inertia2 = m.add(Inertia{.name = "inertia2", .J = 5, .phi0 = pi / 2});
  m.connect(sd.b, inertia1.a);
  m.connect(eb.b, inertia2.a);
  m.connect(fixed1.flange(), sd.a);
  m.connect(fixed2.flange(), eb.a);
  return e;
}

Example elastic_bearing() {
  Example e{"ElasticBearing", {}, experiment(10.0, 1e-2), {"housing.w", "shaft.w", "load.w"}};
  Model& m = e.model;
  auto shaft = m.add(Inertia{.name = "shaft", .J = 1});
  auto load = m.add(Inertia{.name = "load", .J = 50});
  auto spring = m.add(Spring{.name = "spring", .c = 1e3});
  auto fixed = m.add(Fixed{.name = "fixed"});
  auto sd = m.add(SpringDamper{.name = "springDamper", .c = 1e5, .d = 5});
  auto torque = m.add(Torque{.name = "torque", .tau = Ramp<double>{100.0, 5.0, 0.0, 0.0}});
  auto gear = m.add(IdealGear{.name = "idealGear", .ratio = 3});
  auto housing = m.add(Inertia{.name = "housing", .J = 5});
  m.connect(torque.flange(), shaft.a);
  m.connect(spring.b, load.a);
  m.connect(sd.a, fixed.flange());
  m.connect(shaft.b, gear.a);
  m.connect(gear.b, spring.a);
  m.connect(gear.support, housing.b);
  m.connect(fixed.flange(), torque.support);
  m.connect(housing.a, sd.b);  // through the (ideal) multi-sensor of the Modelica model
  return e;
}

Example coupled_clutches() {
  Example e{"CoupledClutches", {}, experiment(1.5, 1e-3),
            {"J1.w", "J2.w", "J3.w", "J4.w", "clutch1.tau", "clutch2.tau", "clutch3.tau"}};
  Model& m = e.model;
  auto j1 = m.add(Inertia{.name = "J1", .J = 1, .w0 = 10});
  auto torque = m.add(Torque{.name = "torque", .tau = Sine<double>{10.0, 5.0, 0.0, 0.0, 0.0}});
  auto c1 = m.add(Clutch{.name = "clutch1", .peak = 1.1, .fn_max = 20,
                         .f_normalized = Sine<double>{1.0, 0.2, std::numbers::pi / 2, 0.0, 0.0}});
  auto j2 = m.add(Inertia{.name = "J2", .J = 1});
  auto c2 = m.add(Clutch{.name = "clutch2", .peak = 1.1, .fn_max = 20, .f_normalized = Step<double>{1.0, 0.0, 0.4}});
  auto j3 = m.add(Inertia{.name = "J3", .J = 1});
  auto c3 = m.add(Clutch{.name = "clutch3", .peak = 1.1, .fn_max = 20, .f_normalized = Step<double>{1.0, 0.0, 0.9}});
  auto j4 = m.add(Inertia{.name = "J4", .J = 1});
  auto fixed = m.add(Fixed{.name = "fixed"});
  m.connect(torque.flange(), j1.a);
  m.connect(j1.b, c1.a);
  m.connect(c1.b, j2.a);
  m.connect(j2.b, c2.a);
  m.connect(c2.b, j3.a);
  m.connect(j3.b, c3.a);
  m.connect(c3.b, j4.a);
  m.connect(fixed.flange(), torque.support);
  return e;
}

Example one_way_clutch() {
  Example e{"OneWayClutch", {}, experiment(2.0, 1e-3), {"inertiaIn.w", "inertiaOut.w", "oneWayClutch.tau"}};
  Model& m = e.model;
  auto in = m.add(Inertia{.name = "inertiaIn", .J = 1, .w0 = -0.5});
  auto out = m.add(Inertia{.name = "inertiaOut", .J = 1});
  auto clutch = m.add(OneWayClutch{.name = "oneWayClutch", .peak = 25, .fn_max = 3,
                                   .f_normalized = Pulse<double>{1.0, 50.0, 1.3, -1, 0.0, 0.3}});
  auto torque = m.add(Torque{.name = "torque", .tau = Sine<double>{10.0, 3.0, 0.0, 0.0, 0.0}});
  m.connect(torque.flange(), in.a);
  m.connect(in.b, clutch.a);
  m.connect(clutch.b, out.a);
  return e;
}

Example simple_gear_shift() {
  Example e{"SimpleGearShift", {}, experiment(5.0, 1e-2), {"engine.w", "load.w"}};
  Model& m = e.model;
  auto torque = m.add(Torque{.name = "torqueStep", .tau = Step<double>{20.0, 0.0, 0.5}});
  auto engine = m.add(Inertia{.name = "engine", .J = 1});
  auto planetary = m.add(IdealPlanetary{.name = "idealPlanetary", .ratio = 75.0 / 50.0});
  auto load = m.add(Inertia{.name = "load", .J = 10});
  auto quadratic = m.add(QuadraticSpeedDependentTorque{.name = "quadraticSpeedDependentTorque", .tau_nominal = -20,
                                                       .w_nominal = 10.471975511966});
  const Ramp<double> ramp{1.0, 0.1, 0.0, 2.0};
  auto clutch = m.add(Clutch{.name = "clutch", .cgeo = 2, .fn_max = 100, .f_normalized = ramp});
  auto brake = m.add(Brake{.name = "brake", .cgeo = 2, .fn_max = 100,
                           .f_normalized = Signal([ramp](double t) { return 1 - ramp(t); }, {2.0, 2.1})});
  m.connect(torque.flange(), engine.a);
  m.connect(quadratic.flange(), load.b);
  m.connect(engine.b, planetary.sun());
  m.connect(planetary.sun(), clutch.a);
  m.connect(planetary.ring(), clutch.b);
  m.connect(planetary.ring(), brake.a);
  m.connect(planetary.carrier(), load.a);
  return e;
}

Example test_friction() {
  Example e{"TestFriction", {}, experiment(1.1, 1e-3),
            {"inertia.w", "inertia1.w", "inertia2.w", "inertia3.w", "inertia4.w", "inertia5.w"}};
  Model& m = e.model;
  const Sine<double> sine{10.0, 1.0, 0.0, 0.0, 0.0};
  const Step<double> step{100.0, 0.0, 0.5};
  auto torque = m.add(Torque{.name = "torque", .tau = sine});
  auto inertia = m.add(Inertia{.name = "inertia", .J = 1});
  auto bearing = m.add(BearingFriction{.name = "bearingFriction", .tau_pos = {{0.0, 1.0}}});
  m.connect(torque.flange(), inertia.a);
  m.connect(inertia.b, bearing.a);
  auto torque1 = m.add(Torque{.name = "torque1", .tau = sine});
  auto inertia1 = m.add(Inertia{.name = "inertia1", .J = 1});
  auto brake = m.add(Brake{.name = "brake", .fn_max = 1, .f_normalized = step});
  m.connect(torque1.flange(), inertia1.a);
  m.connect(inertia1.b, brake.a);
  auto torque2 = m.add(Torque{.name = "torque2", .tau = sine});
  auto inertia2 = m.add(Inertia{.name = "inertia2", .J = 1});
  auto clutch = m.add(Clutch{.name = "clutch", .fn_max = 1, .f_normalized = step});
  auto inertia3 = m.add(Inertia{.name = "inertia3", .J = 1});
  m.connect(torque2.flange(), inertia2.a);
  m.connect(inertia2.b, clutch.a);
  m.connect(clutch.b, inertia3.a);
  auto torque3 = m.add(Torque{.name = "torque3", .tau = sine});
  auto inertia4 = m.add(Inertia{.name = "inertia4", .J = 1});
  auto inertia5 = m.add(Inertia{.name = "inertia5", .J = 1});
  auto one_way = m.add(OneWayClutch{.name = "oneWayClutch", .fn_max = 1, .f_normalized = step});
  m.connect(torque3.flange(), inertia4.a);
  m.connect(one_way.b, inertia4.b);
  m.connect(one_way.a, inertia5.a);
  return e;
}

Example lossy_gear_demo1() {
  Example e{"LossyGearDemo1", {}, experiment(0.5, 1e-3), {"Inertia1.w", "Inertia2.w", "gear.tau_loss", "gear.mode"}};
  Model& m = e.model;
  // lossTable = [0, 0.5, 0.5, 0, 0]: mesh efficiency 0.5 in both power-flow directions, no bearing friction.
  auto gear = m.add(LossyGear{.name = "gear", .ratio = 2, .eta1 = 0.5, .eta2 = 0.5});
  auto inertia1 = m.add(Inertia{.name = "Inertia1", .J = 1});
  auto inertia2 = m.add(Inertia{.name = "Inertia2", .J = 1.5});
  auto torque1 = m.add(Torque{.name = "torque1", .tau = Sine<double>{10.0, 1.0, 0.0, 0.0, 0.0}});
  auto torque2 = m.add(Torque{.name = "torque2", .tau = Ramp<double>{5.0, 2.0, -10.0, 0.0}});
  auto fixed = m.add(Fixed{.name = "fixed"});
  m.connect(inertia1.b, gear.a);
  m.connect(gear.b, inertia2.a);
  m.connect(torque1.flange(), inertia1.a);
  m.connect(torque2.flange(), inertia2.b);
  m.connect(fixed.flange(), gear.support);
  m.connect(fixed.flange(), torque1.support);
  m.connect(fixed.flange(), torque2.support);
  return e;
}

std::vector<Example> all_examples() {
  std::vector<Example> v;
  for (auto* make : {&first, &first_grounded, &friction, &backlash, &elastic_bearing, &coupled_clutches, &one_way_clutch,
                     &simple_gear_shift, &test_friction, &lossy_gear_demo1})
    v.push_back(make());
  return v;
}

}  // namespace phm::dynamics::rotational::msl
