// Run-time composition of rotational models from JSON: the model file format
// "phm.dynamics.model" version 1 (docs/dynamics.md §10). A ModelFile is the parsed document;
// build() gives the same rotational::Model the C++ API builds, and model_to_json() writes the
// document back so that from_json(to_json(x)) == x exactly. Component fields come from one
// field table per type (detail/component_fields.hpp), shared with validation.
#ifndef PHM_DYNAMICS_MODEL_JSON_HPP
#define PHM_DYNAMICS_MODEL_JSON_HPP

#include <phm/dynamics/rotational.hpp>

#include <nlohmann/json.hpp>

#include <array>
#include <map>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace phm::dynamics::rotational {

/// A piecewise-linear time table as a signal block of a model file.
struct TableSignal {
  TimeTable rows;
};

/// A signal as a model file describes it (MSL Blocks.Sources names).
using SignalSpec = std::variant<Constant<double>, Step<double>, Ramp<double>, Sine<double>, ExpSine<double>,
                                Trapezoid<double>, Pulse<double>, TableSignal>;
[[nodiscard]] Signal make_signal(const SignalSpec& spec);

/// Every component type a model file can name.
using ComponentValue = std::variant<Inertia, Fixed, IdealGear, IdealPlanetary, LossyGear, Spring, Damper, SpringDamper,
                                    ElastoBacklash, Torque, QuadraticSpeedDependentTorque, BearingFriction, Brake, Clutch,
                                    OneWayClutch>;

/// One component: its value and the descriptions of its signal members (by field key).
struct ComponentSpec {
  ComponentValue value;
  std::map<std::string, SignalSpec> signals;
};

/// A whole model file.
struct ModelFile {
  std::vector<ComponentSpec> components;
  std::vector<std::array<std::string, 2>> connections;  ///< "component.flange" pairs
  Options options;                                       ///< key "experiment"
  std::vector<std::string> outputs;                      ///< result columns to write (empty: all)
  /// The runtime model (components in file order, then the connections), validated.
  /// @throws phm::invalid_argument naming the component or connection.
  [[nodiscard]] Model build() const;
};

/// Read a "phm.dynamics.model" document. @throws phm::invalid_argument naming the component and key
/// (unknown type or key, bad value, unknown flange, and everything Model::validate() refuses).
[[nodiscard]] ModelFile model_from_json(const nlohmann::json& doc, std::string_view path = "model");
/// Write it back (every field, defaults included).
[[nodiscard]] nlohmann::json model_to_json(const ModelFile& model);
/// The JSON object of one component (as in the "components" array).
[[nodiscard]] nlohmann::json component_to_json(const ComponentSpec& component);
[[nodiscard]] ComponentSpec component_from_json(const nlohmann::json& j, std::string_view path);

}  // namespace phm::dynamics::rotational

#endif  // PHM_DYNAMICS_MODEL_JSON_HPP
