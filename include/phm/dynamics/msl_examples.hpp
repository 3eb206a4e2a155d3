// The Modelica Standard Library's Rotational example models, built from phm::dynamics::rotational
// components with the parameters of their Modelica sources (Modelica.Mechanics.Rotational.Examples
// and ModelicaTest.Rotational.TestFriction). docs/msl_examples.md lists them with their checks.
#ifndef PHM_DYNAMICS_MSL_EXAMPLES_HPP
#define PHM_DYNAMICS_MSL_EXAMPLES_HPP

#include <phm/dynamics/rotational.hpp>

#include <string>
#include <vector>

namespace phm::dynamics::rotational::msl {

/// A ready-to-run example: the model, MSL's experiment settings, and the signals it plots.
struct Example {
  std::string name;
  Model model;
  Options options;
  std::vector<std::string> signals;
};

[[nodiscard]] Example first();              ///< First: motor, gear with support, spring, damper to housing
[[nodiscard]] Example first_grounded();     ///< FirstGrounded: First with grounded torque and gear
[[nodiscard]] Example friction();           ///< Friction: clutch, spring–damper, brake
[[nodiscard]] Example backlash();           ///< Backlash: spring–damper vs elasto-backlash (ElastoBacklash2 left out)
[[nodiscard]] Example elastic_bearing();    ///< ElasticBearing: gear housing as an inertia on a spring–damper
[[nodiscard]] Example coupled_clutches();   ///< CoupledClutches: 4 inertias, 3 clutches
[[nodiscard]] Example one_way_clutch();     ///< OneWayClutch: periodically engaged one-way clutch
[[nodiscard]] Example simple_gear_shift();  ///< SimpleGearShift: planetary gear, clutch and brake
[[nodiscard]] Example test_friction();      ///< ModelicaTest TestFriction: bearing, brake, clutch, one-way clutch
[[nodiscard]] Example lossy_gear_demo1();   ///< LossyGearDemo1: gear efficiency 0.5 leading to stuck motion
/// All of the above, in this order.
[[nodiscard]] std::vector<Example> all_examples();

}  // namespace phm::dynamics::rotational::msl

#endif  // PHM_DYNAMICS_MSL_EXAMPLES_HPP
