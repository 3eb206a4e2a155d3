// A composable 1-D rotational mechanics library in the spirit of the Modelica Standard Library
// (MSL) package Modelica.Mechanics.Rotational: components with flanges, connected into chains
// and trees, simulated by a hybrid integrator with exact friction events (see docs/dynamics.md §9).
//
// Formulation. Connected flanges share one angle: they form a *node*. Every node not held by a
// Fixed housing carries the states (φ, ω) and the sum J of the inertias on it (possibly 0). Force
// elements (springs, dampers, sources, user components) add torques f(t, φ, ω) to their nodes;
// kinematic elements (gears, planetary gears, stuck friction elements, prescribed motion) add
// rows G ω̇ = r(t). At every instant the accelerations and the constraint torques λ solve
//     [ M  Gᵀ ] [ ω̇ ]   [ f ]
//     [ G  0  ] [ λ ] = [ r ]                               (Lagrange multipliers)
// so several locked friction elements are solved together, as Modelica tools do. The inverse is
// cached per configuration (the set of locked friction elements).
#ifndef PHM_DYNAMICS_ROTATIONAL_HPP
#define PHM_DYNAMICS_ROTATIONAL_HPP

#include <phm/core.hpp>
#include <phm/dynamics/rotational_components.hpp>

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace phm::dynamics::rotational {

namespace detail {
struct Assembly;
}

/// A model: components and their connections. Add components, connect flanges, simulate.
class Model {
 public:
  Model();
  ~Model();
  Model(const Model&);
  Model& operator=(const Model&);
  Model(Model&&) noexcept;
  Model& operator=(Model&&) noexcept;

  Part add(Inertia inertia);
  Part add(Fixed fixed);
  Part add(IdealGear gear);
  Part add(IdealPlanetary planetary);
  Part add(LossyGear gear);     ///< ports flange_a, flange_b, support (unconnected: the housing)
  Part add(Friction friction);  ///< BearingFriction, Brake, Clutch, OneWayClutch (see the factories)
  Part add(Motion motion);      ///< Speed / Position sources
  /// Any force element, built-in (Spring, Damper, ...) or the user's own (concept ForceElement).
  template <ForceElement E>
  Part add(E element) {
    return add_force(std::make_shared<detail::ForceModel<E>>(std::move(element)));
  }

  /// Connect two flanges (Modelica `connect`): they then share one angle.
  void connect(Flange a, Flange b);

  /// Number of components.
  [[nodiscard]] std::size_t size() const noexcept;
  /// Name of component `index`.
  [[nodiscard]] const std::string& name(std::size_t index) const;
  /// Check the model and throw phm::invalid_argument naming the component on error:
  /// bad parameters, an unconnected flange, two Fixed flanges on one node or locked against each
  /// other through gears, initial speeds violating a gear, a singular (ill-posed) configuration.
  void validate() const;

  /// Internal: the assembled model (used by simulate()).
  [[nodiscard]] const detail::Assembly& assembly() const;

 private:
  Part add_force(std::shared_ptr<const detail::ForceBase> element);
  struct Impl;
  std::unique_ptr<Impl> impl_;
  friend struct detail::Assembly;
};

/// Integrator settings of the component simulator.
struct Options {
  double duration = 1;        ///< simulated time [s]
  double sample_rate = 1000;  ///< output grid t_k = k / sample_rate, k = 0 .. round(duration·fs) [Hz]
  double abs_tol = 1e-10;     ///< absolute error tolerance per step
  double rel_tol = 1e-8;      ///< relative error tolerance per step
  double max_step = 1e-2;     ///< largest step [s]
  double initial_step = 1e-5; ///< first step after a (re)start [s]
  double event_tol = 1e-13;   ///< width of the bracket of a located event [s]
  std::size_t max_steps = 10'000'000;
  bool track_energy = false;  ///< record the energy ledger (columns energy.*)
};

/// A located switch of a friction element.
struct SwitchEvent {
  double time = 0;
  std::string component;
  FrictionMode from = FrictionMode::stuck;
  FrictionMode to = FrictionMode::stuck;
};

/// Sampled result. Columns: for every node-bearing component "<name>.phi", "<name>.w",
/// "<name>.a" (its first flange: inertias, friction elements' moving flange, Fixed excluded);
/// "<name>.tau" for force elements (MSL's `tau`), friction elements (friction torque, the
/// constraint torque when stuck) and kinematic elements (λ); "<name>.mode" for friction
/// elements (−1/0/+1); with track_energy "energy.kinetic", "energy.stored", "energy.work"
/// (work of sources and active user elements), "energy.dissipated", "energy.residual".
struct Result {
  Vector t;
  Matrix values;                  ///< N × columns
  std::vector<std::string> names; ///< column names
  std::vector<SwitchEvent> events;
  Status status = Status::ok;
  std::size_t steps = 0, rhs_evaluations = 0, time_events = 0;
  /// Column by name. @throws phm::invalid_argument listing the names.
  [[nodiscard]] Vector column(std::string_view name) const;
};

/// Simulate `model` from t = 0 (initial states from the inertias) and sample it on the grid.
/// Numerical outcomes are in Result::status, never thrown; bad models/options throw
/// phm::invalid_argument naming the component.
[[nodiscard]] Result simulate(const Model& model, const Options& options = {});

}  // namespace phm::dynamics::rotational

#endif  // PHM_DYNAMICS_ROTATIONAL_HPP
