// The field table of every rotational component and signal block: each type's parameters are
// listed ONCE here (key, member, rule), and the same table drives validation (Checker), the JSON
// reader and the JSON writer (src/dynamics/model_json.cpp), so they cannot drift apart.
#ifndef PHM_DYNAMICS_DETAIL_COMPONENT_FIELDS_HPP
#define PHM_DYNAMICS_DETAIL_COMPONENT_FIELDS_HPP

#include <phm/dynamics/rotational_components.hpp>

#include <array>
#include <cmath>
#include <string>
#include <string_view>

namespace phm::dynamics::rotational::detail {

/// What a number must satisfy.
enum class Rule { finite, non_negative, positive, non_zero, at_least_one, efficiency };

/// Visits the fields of a component: v.number(key, member, rule), v.boolean(key, member),
/// v.table(key, member), v.signal(key, member).
template <class V> void fields(Inertia& c, V& v) {
  v.number("J", c.J, Rule::non_negative);
  v.number("phi0", c.phi0, Rule::finite);
  v.number("w0", c.w0, Rule::finite);
}
template <class V> void fields(Fixed& c, V& v) { v.number("phi0", c.phi0, Rule::finite); }
template <class V> void fields(IdealGear& c, V& v) { v.number("ratio", c.ratio, Rule::non_zero); }
template <class V> void fields(IdealPlanetary& c, V& v) { v.number("ratio", c.ratio, Rule::positive); }
template <class V> void fields(LossyGear& c, V& v) {
  v.number("ratio", c.ratio, Rule::non_zero);
  v.number("eta1", c.eta1, Rule::efficiency);
  v.number("eta2", c.eta2, Rule::efficiency);
  v.number("tau_bf1", c.tau_bf1, Rule::non_negative);
  v.number("tau_bf2", c.tau_bf2, Rule::non_negative);
}
template <class V> void fields(Spring& c, V& v) {
  v.number("c", c.c, Rule::non_negative);
  v.number("phi_rel0", c.phi_rel0, Rule::finite);
}
template <class V> void fields(Damper& c, V& v) { v.number("d", c.d, Rule::non_negative); }
template <class V> void fields(SpringDamper& c, V& v) {
  v.number("c", c.c, Rule::non_negative);
  v.number("d", c.d, Rule::non_negative);
  v.number("phi_rel0", c.phi_rel0, Rule::finite);
}
template <class V> void fields(ElastoBacklash& c, V& v) {
  v.number("c", c.c, Rule::non_negative);
  v.number("d", c.d, Rule::non_negative);
  v.number("b", c.b, Rule::non_negative);
  v.number("phi_rel0", c.phi_rel0, Rule::finite);
}
template <class V> void fields(Torque& c, V& v) { v.signal("tau", c.tau); }
template <class V> void fields(QuadraticSpeedDependentTorque& c, V& v) {
  v.number("tau_nominal", c.tau_nominal, Rule::finite);
  v.number("w_nominal", c.w_nominal, Rule::positive);
  v.boolean("same_direction", c.same_direction);
}
template <class V> void fields(BearingFriction& c, V& v) {
  v.table("tau_pos", c.tau_pos);
  v.number("peak", c.peak, Rule::at_least_one);
}
/// Brake, Clutch and OneWayClutch share their parameters (MSL: the same PartialFriction data).
template <class F, class V>
  requires(std::same_as<F, Brake> || std::same_as<F, Clutch> || std::same_as<F, OneWayClutch>)
void fields(F& c, V& v) {
  v.table("mu_pos", c.mu_pos);
  v.number("peak", c.peak, Rule::at_least_one);
  v.number("cgeo", c.cgeo, Rule::non_negative);
  v.number("fn_max", c.fn_max, Rule::non_negative);
  v.signal("f_normalized", c.f_normalized);
}

/// Type names (MSL's) and flange names, per component type.
template <class T> struct Describe;
#define PHM_ROTATIONAL_DESCRIBE(T, ...)                                        \
  template <> struct Describe<T> {                                             \
    static constexpr std::string_view type = #T;                               \
    static constexpr auto ports = std::to_array<std::string_view>(__VA_ARGS__); \
  }
PHM_ROTATIONAL_DESCRIBE(Inertia, {"flange_a", "flange_b"});
PHM_ROTATIONAL_DESCRIBE(Fixed, {"flange"});
PHM_ROTATIONAL_DESCRIBE(IdealGear, {"flange_a", "flange_b", "support"});
PHM_ROTATIONAL_DESCRIBE(IdealPlanetary, {"sun", "ring", "carrier"});
PHM_ROTATIONAL_DESCRIBE(LossyGear, {"flange_a", "flange_b", "support"});
PHM_ROTATIONAL_DESCRIBE(Spring, {"flange_a", "flange_b"});
PHM_ROTATIONAL_DESCRIBE(Damper, {"flange_a", "flange_b"});
PHM_ROTATIONAL_DESCRIBE(SpringDamper, {"flange_a", "flange_b"});
PHM_ROTATIONAL_DESCRIBE(ElastoBacklash, {"flange_a", "flange_b"});
PHM_ROTATIONAL_DESCRIBE(Torque, {"flange", "support"});
PHM_ROTATIONAL_DESCRIBE(QuadraticSpeedDependentTorque, {"flange", "support"});
PHM_ROTATIONAL_DESCRIBE(BearingFriction, {"flange_a", "flange_b", "support"});
PHM_ROTATIONAL_DESCRIBE(Brake, {"flange_a", "flange_b", "support"});
PHM_ROTATIONAL_DESCRIBE(Clutch, {"flange_a", "flange_b"});
PHM_ROTATIONAL_DESCRIBE(OneWayClutch, {"flange_a", "flange_b"});
#undef PHM_ROTATIONAL_DESCRIBE

/// Throws "<component>.<key>: ..." for a number that breaks its rule.
void check_rule(std::string_view component, std::string_view key, double value, Rule rule);

/// The validation visitor: checks every number against its rule, tables and signals for shape.
struct Checker {
  std::string_view component;
  void number(std::string_view key, double x, Rule rule) const { check_rule(component, key, x, rule); }
  void boolean(std::string_view, bool) const {}
  void table(std::string_view key, const TimeTable& t) const;
  void signal(std::string_view key, const Signal& s) const;
};

/// Validate a component through its field table.
template <class T> void check_fields(const T& component) {
  Checker checker{component.name};
  T copy = component;  // the table visits mutable members; checking never changes them
  fields(copy, checker);
}

}  // namespace phm::dynamics::rotational::detail

#endif  // PHM_DYNAMICS_DETAIL_COMPONENT_FIELDS_HPP
