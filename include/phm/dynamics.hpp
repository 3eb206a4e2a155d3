// phm::dynamics — the Modelica-faithful drivetrain simulator and degradation scenarios
// (paper §2–3). docs/dynamics.md explains the model, its equations and every default.
//   dynamics/sources.hpp     MSL Trapezoid, Sine, ExpSine, Constant; time tables
//   dynamics/drivetrain.hpp  parameters: friction (MSL BearingFriction), drive, disturbance
//   dynamics/simulate.hpp    event-driven Boost.Odeint integration, uniform-grid observer
//   dynamics/modes.hpp       Table 2 (M0–M9) and Table 1 (FMEA) as data
//   dynamics/scenario.hpp    per-mode runs in parallel, transient dropped, seeded noise
//   dynamics/json.hpp        JSON for all of the above
#ifndef PHM_DYNAMICS_HPP
#define PHM_DYNAMICS_HPP

#include <phm/core.hpp>
#include <phm/dynamics/drivetrain.hpp>
#include <phm/dynamics/sources.hpp>
#include <phm/dynamics/simulate.hpp>
#include <phm/dynamics/modes.hpp>
#include <phm/dynamics/scenario.hpp>
#include <phm/dynamics/json.hpp>
#include <phm/dynamics/rotational.hpp>
#include <phm/dynamics/model_json.hpp>
#include <phm/dynamics/msl_examples.hpp>
#include <phm/dynamics/preset.hpp>

#endif  // PHM_DYNAMICS_HPP
