// The paper's drivetrain (phm::dynamics::Drivetrain) as a phm::dynamics::rotational model built
// from components: Torque(drive) → Inertia Jm ⟂ Brake(bearing friction, normal force s(t)) →
// SpringDamper(c, d, φ_rel0) → Inertia JL ← Torque(disturbance). simulate(Drivetrain) keeps its
// specialised fast path; this model is the same equations assembled generically (tested equal).
#ifndef PHM_DYNAMICS_PRESET_HPP
#define PHM_DYNAMICS_PRESET_HPP

#include <phm/dynamics/drivetrain.hpp>
#include <phm/dynamics/rotational.hpp>

namespace phm::dynamics::rotational {

/// Component names: "drive", "motor", "bearing", "spring_damper", "load", "disturbance", "housing".
/// @throws phm::invalid_argument for what the component model does not express: the rigid
/// variant, the regularized friction law, a state-dependent custom disturbance.
[[nodiscard]] Model drivetrain_model(const Drivetrain& drivetrain);

}  // namespace phm::dynamics::rotational

#endif  // PHM_DYNAMICS_PRESET_HPP
