// Components of phm::dynamics::rotational (MSL Modelica.Mechanics.Rotational counterparts).
// Sign conventions (as MSL): a two-flange element has φ_rel = φ_b − φ_a, ω_rel = ω_b − ω_a and a
// torque `tau` that acts as +tau on the shaft at flange_a and −tau on the shaft at flange_b (MSL
// flange_b.tau = tau). Units SI: rad, rad/s, N·m, kg·m², N·m/rad, N·m·s/rad.
#ifndef PHM_DYNAMICS_ROTATIONAL_COMPONENTS_HPP
#define PHM_DYNAMICS_ROTATIONAL_COMPONENTS_HPP

#include <phm/core.hpp>
#include <phm/dynamics/drivetrain.hpp>
#include <phm/dynamics/simulate.hpp>
#include <phm/dynamics/sources.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <functional>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace phm::dynamics::rotational {

// ---- Signals ---------------------------------------------------------------------------

/// A signal block: y = s(t); optionally `s.next_kink(after)` (its next discontinuity of value or slope).
template <class S>
concept SignalBlock = requires(const S& s, double t) {
  { s(t) } -> std::convertible_to<double>;
};

/// A type-erased signal u(t) with its kinks (hit exactly by the integrator as time events).
/// Built from any SignalBlock: Constant, Step, Ramp, Sine, ExpSine, Trapezoid, Pulse, a time
/// table (`table_signal`) or a user callable (give its kink times in `kinks`).
struct Signal {
  std::function<double(double)> value;
  std::function<double(double)> next_kink;  ///< empty: no kinks
  Signal() : Signal(Constant<double>{0.0}) {}
  Signal(double constant) : Signal(Constant<double>{constant}) {}  // NOLINT: a number is a constant signal
  template <SignalBlock S>
    requires(!std::same_as<std::decay_t<S>, Signal> && !std::is_arithmetic_v<std::decay_t<S>>)
  Signal(S block, std::vector<double> kinks = {}) {  // NOLINT: any block converts
    if constexpr (requires(const S& s, double t) { s.next_kink(t); }) {
      next_kink = [block](double after) { return static_cast<double>(block.next_kink(after)); };
    } else if (!kinks.empty()) {
      next_kink = [kinks](double after) {
        const double a = dynamics::detail::after_with_slack(after);
        for (const double k : kinks)
          if (k > a) return k;
        return std::numeric_limits<double>::infinity();
      };
    }
    value = [b = std::move(block)](double t) { return static_cast<double>(b(t)); };
  }
  [[nodiscard]] double operator()(double t) const { return value(t); }
  [[nodiscard]] double kink_after(double t) const {
    return next_kink ? next_kink(t) : std::numeric_limits<double>::infinity();
  }
};

/// A piecewise-linear time table signal (rows (t, y); held constant outside).
[[nodiscard]] Signal table_signal(TimeTable table);

// ---- Flanges and parts -----------------------------------------------------------------

/// One flange of one component of a Model.
struct Flange {
  std::size_t component = static_cast<std::size_t>(-1);
  int port = -1;  ///< 0 = flange_a (or flange / sun), 1 = flange_b (ring), 2 = support (carrier)
};

/// What Model::add returns: the component's index and its flanges (port −1 when absent).
struct Part {
  std::size_t index = 0;
  Flange a, b, support;
  [[nodiscard]] Flange flange() const noexcept { return a; }
  [[nodiscard]] Flange sun() const noexcept { return a; }
  [[nodiscard]] Flange ring() const noexcept { return b; }
  [[nodiscard]] Flange carrier() const noexcept { return support; }
};

// ---- Force elements (the extension point) ----------------------------------------------

/// What a force element sees and writes at one instant. Per port (in the order of the
/// element's `port_names`): angle and speed of its node; it writes the torque it exerts ON the
/// shaft at that port (positive accelerates in +φ). Internal states z and their derivatives dz.
struct ForceContext {
  double t = 0;
  std::span<const double> phi, w, z;
  std::span<double> torque, dz;
};

/// A force element: `name`, a static `port_names` array (names among "flange_a", "flange_b",
/// "flange", "support"), and `double evaluate(ForceContext&) const` that writes the torques
/// and returns the element's characteristic torque (MSL `tau`). Optional members, detected:
/// `static constexpr std::size_t state_count` with `initial_state()` (an array of that size),
/// `double stored_energy(const ForceContext&) const` (potential energy [J]),
/// `static constexpr bool passive` (true: it can only store or dissipate energy),
/// `double next_kink(double) const` (time events), `void validate() const`.
template <class E>
concept ForceElement = requires(const E& e, ForceContext& c) {
  { e.name } -> std::convertible_to<std::string>;
  { E::port_names.size() } -> std::convertible_to<std::size_t>;
  { e.evaluate(c) } -> std::convertible_to<double>;
};

namespace detail {
/// Type erasure of a ForceElement (one virtual call per element per right-hand side).
struct ForceBase {
  virtual ~ForceBase() = default;
  [[nodiscard]] virtual std::string name() const = 0;
  [[nodiscard]] virtual std::vector<std::string_view> ports() const = 0;
  [[nodiscard]] virtual std::size_t states() const = 0;
  virtual void initial_state(std::span<double> z) const = 0;
  virtual double evaluate(ForceContext& c) const = 0;
  [[nodiscard]] virtual double stored_energy(const ForceContext& c) const = 0;
  [[nodiscard]] virtual bool passive() const = 0;
  [[nodiscard]] virtual double next_kink(double after) const = 0;
  virtual void validate() const = 0;
};

template <ForceElement E>
struct ForceModel final : ForceBase {
  E e;
  explicit ForceModel(E element) : e(std::move(element)) {}
  [[nodiscard]] std::string name() const override { return std::string(e.name); }
  [[nodiscard]] std::vector<std::string_view> ports() const override {
    return std::vector<std::string_view>(E::port_names.begin(), E::port_names.end());
  }
  [[nodiscard]] std::size_t states() const override {
    if constexpr (requires { E::state_count; }) return E::state_count;
    else return 0;
  }
  void initial_state(std::span<double> z) const override {
    if constexpr (requires { E::state_count; }) {
      const auto z0 = e.initial_state();
      std::copy(z0.begin(), z0.end(), z.begin());
    }
  }
  double evaluate(ForceContext& c) const override { return e.evaluate(c); }
  [[nodiscard]] double stored_energy(const ForceContext& c) const override {
    if constexpr (requires { e.stored_energy(c); }) return e.stored_energy(c);
    else return 0;
  }
  [[nodiscard]] bool passive() const override {
    if constexpr (requires { E::passive; }) return E::passive;
    else return false;
  }
  [[nodiscard]] double next_kink(double after) const override {
    if constexpr (requires { e.next_kink(after); }) return e.next_kink(after);
    else return std::numeric_limits<double>::infinity();
  }
  void validate() const override {
    if constexpr (requires { e.validate(); }) e.validate();
  }
};

/// Checks shared by the components: finite, positive, non-negative (message names the component).
void check_finite(std::string_view component, std::string_view key, double value);
void check_positive(std::string_view component, std::string_view key, double value);
void check_non_negative(std::string_view component, std::string_view key, double value);
}  // namespace detail

/// MSL `Components.Spring`: tau = c·(φ_rel − φ_rel0); stored energy ½c(φ_rel − φ_rel0)².
struct Spring {
  static constexpr std::array<std::string_view, 2> port_names{"flange_a", "flange_b"};
  static constexpr bool passive = true;
  std::string name = "spring";
  double c = 1;         ///< stiffness [N·m/rad], >= 0
  double phi_rel0 = 0;  ///< unstretched relative angle [rad]
  double evaluate(ForceContext& x) const {
    const double tau = c * (x.phi[1] - x.phi[0] - phi_rel0);
    x.torque[0] = tau;
    x.torque[1] = -tau;
    return tau;
  }
  [[nodiscard]] double stored_energy(const ForceContext& x) const {
    const double e = x.phi[1] - x.phi[0] - phi_rel0;
    return 0.5 * c * e * e;
  }
  void validate() const;
};

/// MSL `Components.Damper`: tau = d·ω_rel; dissipates d·ω_rel².
struct Damper {
  static constexpr std::array<std::string_view, 2> port_names{"flange_a", "flange_b"};
  static constexpr bool passive = true;
  std::string name = "damper";
  double d = 0;  ///< damping [N·m·s/rad], >= 0
  double evaluate(ForceContext& x) const {
    const double tau = d * (x.w[1] - x.w[0]);
    x.torque[0] = tau;
    x.torque[1] = -tau;
    return tau;
  }
  void validate() const;
};

/// MSL `Components.SpringDamper`: tau = c·(φ_rel − φ_rel0) + d·ω_rel.
struct SpringDamper {
  static constexpr std::array<std::string_view, 2> port_names{"flange_a", "flange_b"};
  static constexpr bool passive = true;
  std::string name = "spring_damper";
  double c = 1, d = 0, phi_rel0 = 0;  ///< [N·m/rad], [N·m·s/rad], [rad]
  double evaluate(ForceContext& x) const {
    const double tau = c * (x.phi[1] - x.phi[0] - phi_rel0) + d * (x.w[1] - x.w[0]);
    x.torque[0] = tau;
    x.torque[1] = -tau;
    return tau;
  }
  [[nodiscard]] double stored_energy(const ForceContext& x) const {
    const double e = x.phi[1] - x.phi[0] - phi_rel0;
    return 0.5 * c * e * e;
  }
  void validate() const;
};

/// MSL `Components.ElastoBacklash`: a spring–damper with a gap of total width b. With
/// Δ = φ_rel − φ_rel0: tau = 0 for |Δ| <= b/2; else tau_c = c(Δ ∓ b/2) and tau = max(tau_c +
/// d·ω_rel, 0) for Δ > b/2, min(tau_c + d·ω_rel, 0) for Δ < −b/2 (the damper never pulls).
struct ElastoBacklash {
  static constexpr std::array<std::string_view, 2> port_names{"flange_a", "flange_b"};
  static constexpr bool passive = true;
  std::string name = "elasto_backlash";
  double c = 1, d = 0, b = 0, phi_rel0 = 0;  ///< [N·m/rad], [N·m·s/rad], gap [rad] >= 0, [rad]
  double evaluate(ForceContext& x) const {
    const double delta = x.phi[1] - x.phi[0] - phi_rel0;
    const double damp = d * (x.w[1] - x.w[0]);
    double tau = 0;
    if (delta > b / 2) tau = std::max(c * (delta - b / 2) + damp, 0.0);
    else if (delta < -b / 2) tau = std::min(c * (delta + b / 2) + damp, 0.0);
    x.torque[0] = tau;
    x.torque[1] = -tau;
    return tau;
  }
  [[nodiscard]] double stored_energy(const ForceContext& x) const {
    const double delta = x.phi[1] - x.phi[0] - phi_rel0;
    const double e = delta > b / 2 ? delta - b / 2 : (delta < -b / 2 ? delta + b / 2 : 0.0);
    return 0.5 * c * e * e;
  }
  void validate() const;
};

/// MSL `Sources.Torque`: an accelerating torque tau(t) on `flange`, reaction −tau on `support`
/// (an unconnected support is the housing, MSL useSupport = false). Also MSL TorqueStep etc.
/// through the signal (e.g. Step).
struct Torque {
  static constexpr std::array<std::string_view, 2> port_names{"flange", "support"};
  std::string name = "torque";
  Signal tau;  ///< [N·m]
  double evaluate(ForceContext& x) const {
    const double v = tau(x.t);
    x.torque[0] = v;
    x.torque[1] = -v;
    return v;
  }
  [[nodiscard]] double next_kink(double after) const { return tau.kink_after(after); }
};

/// MSL `Sources.QuadraticSpeedDependentTorque`: tau = tau_nominal·(ω/ω_nominal)² on `flange`
/// (ω relative to the support); with `same_direction` false the sign follows ω.
struct QuadraticSpeedDependentTorque {
  static constexpr std::array<std::string_view, 2> port_names{"flange", "support"};
  std::string name = "quadratic_torque";
  double tau_nominal = 1;      ///< [N·m]; negative: a load in the positive direction
  double w_nominal = 1;        ///< [rad/s], > 0
  bool same_direction = true;  ///< MSL TorqueDirection
  double evaluate(ForceContext& x) const {
    const double r = (x.w[0] - x.w[1]) / w_nominal;
    const double v = tau_nominal * (same_direction || r >= 0 ? r * r : -r * r);
    x.torque[0] = v;
    x.torque[1] = -v;
    return v;
  }
  void validate() const;
};

// ---- Inertia, housing, kinematic elements ----------------------------------------------

/// MSL `Components.Inertia`: J·ω̇ = Σ torques on its flanges (flange_a and flange_b are rigid).
struct Inertia {
  std::string name = "inertia";
  double J = 1;     ///< [kg·m²], >= 0
  double phi0 = 0;  ///< initial angle [rad]
  double w0 = 0;    ///< initial speed [rad/s]
};

/// MSL `Components.Fixed`: the housing; its flange stays at phi0.
struct Fixed {
  std::string name = "fixed";
  double phi0 = 0;  ///< [rad]
};

/// MSL `Components.IdealGear`: φ_a − φ_s = ratio·(φ_b − φ_s), lossless (s = support; an
/// unconnected support is the housing).
struct IdealGear {
  std::string name = "gear";
  double ratio = 1;  ///< ω_a / ω_b, != 0
};

/**
 * MSL `Components.LossyGear` (Pelchen, Schweiger, Otter 2002, with the driving-side fix of
 * Bertsch 2009): φ_a − φ_s = ratio·(φ_b − φ_s) and the torque balance
 * 0 = flange_b.tau + ratio·(flange_a.tau − tau_loss), with w_a = ω_a − ω_s and
 * τ_a = flange_a.tau (torque flowing into the gear at flange_a):
 *   w_a > 0, τ_a − τ_bf_a >= 0 (a drives):  tau_loss = (1 − η1)·τ_a + τ_bf1
 *   w_a > 0, τ_a − τ_bf_a <  0 (b drives):  tau_loss = (1 − 1/η2)·τ_a + τ_bf2
 *   w_a < 0, τ_a + τ_bf_a >= 0 (b drives):  tau_loss = (1 − 1/η2)·τ_a − τ_bf2
 *   w_a < 0, τ_a + τ_bf_a <  0 (a drives):  tau_loss = (1 − η1)·τ_a − τ_bf1
 *   w_a = 0: stuck (tau_loss is the constraint torque) until it leaves [tauLossMin, tauLossMax]
 * with τ_bf_a = (τ_bf1 − τ_bf2)/(η1 − 1/η2) (τ_bf1/2 when η1 = η2 = 1). The loss table is one
 * row (|w_a|-independent efficiencies and bearing friction, as in LossyGearDemo1/2).
 */
struct LossyGear {
  std::string name = "lossy_gear";
  double ratio = 1;    ///< ω_a / ω_b, != 0
  double eta1 = 1;     ///< mesh efficiency when flange_a drives, (0, 1]
  double eta2 = 1;     ///< mesh efficiency when flange_b drives, (0, 1]
  double tau_bf1 = 0;  ///< resultant bearing friction w.r.t. flange_a when a drives [N·m], >= 0
  double tau_bf2 = 0;  ///< ... when b drives [N·m], >= 0
  /// True for the lossless table [0, 1, 1, 0, 0] (MSL `ideal`: the gear never sticks).
  [[nodiscard]] bool ideal() const noexcept { return eta1 == 1 && eta2 == 1 && tau_bf1 == 0 && tau_bf2 == 0; }
  /// MSL tau_bf_a: the bearing friction on the flange_a side that decides the driving side.
  [[nodiscard]] double tau_bf_a() const noexcept {
    return eta1 == 1 && eta2 == 1 ? tau_bf1 / 2 : (tau_bf1 - tau_bf2) / (eta1 - 1 / eta2);
  }
  /// Sliding law in one quadrant: τ_a − tau_loss = k·τ_a − c (forward: w_a > 0; a_drives as above).
  [[nodiscard]] std::pair<double, double> law(bool forward, bool a_drives) const noexcept {
    if (forward) return a_drives ? std::pair{eta1, tau_bf1} : std::pair{1 / eta2, tau_bf2};
    return a_drives ? std::pair{eta1, -tau_bf1} : std::pair{1 / eta2, -tau_bf2};
  }
  /// Largest tau_loss a stuck gear carries before rolling forward (MSL tauLossMax_p) ...
  [[nodiscard]] double loss_max(double tau_a) const noexcept {
    return tau_a - tau_bf_a() > 0 ? (1 - eta1) * tau_a + tau_bf1 : (1 - 1 / eta2) * tau_a + tau_bf2;
  }
  /// ... and the smallest before rolling backward (MSL tauLossMin_m).
  [[nodiscard]] double loss_min(double tau_a) const noexcept {
    return tau_a + tau_bf_a() > 0 ? (1 - 1 / eta2) * tau_a - tau_bf2 : (1 - eta1) * tau_a - tau_bf1;
  }
  void validate() const;
};

/// MSL `Components.IdealPlanetary`: (1 + ratio)·φ_carrier = φ_sun + ratio·φ_ring,
/// ratio = z_ring / z_sun. Ports: sun (a), ring (b), carrier (support).
struct IdealPlanetary {
  std::string name = "planetary";
  double ratio = 2;  ///< > 0
};

/**
 * MSL `Components.BearingFriction` (flange to support): sliding torque T(ω) from the table
 * `tau_pos` (rows (ω, τ), linear interpolation and extrapolation, mirrored for ω < 0),
 * breakaway torque peak·T(0); stuck/forward/backward state machine with events.
 */
struct BearingFriction {
  std::string name = "bearing";
  TimeTable tau_pos = {{0.0, 0.0}};  ///< rows (ω [rad/s], τ [N·m]); first ω = 0
  double peak = 1;                   ///< >= 1
};

/// MSL `Components.Brake`: friction between flange and support, τ = cgeo·fn·µ(ω), fn =
/// fn_max·f_normalized(t); no friction (free) while fn <= 0.
struct Brake {
  std::string name = "brake";
  TimeTable mu_pos = {{0.0, 0.5}};  ///< rows (ω [rad/s], µ [-])
  double peak = 1, cgeo = 1, fn_max = 1;  ///< [-], [m], [N]
  Signal f_normalized = 1.0;
};

/// MSL `Components.Clutch`: as Brake, between flange_a and flange_b (ω_rel = ω_b − ω_a).
struct Clutch {
  std::string name = "clutch";
  TimeTable mu_pos = {{0.0, 0.5}};
  double peak = 1, cgeo = 1, fn_max = 1;
  Signal f_normalized = 1.0;
};

/// MSL `Components.OneWayClutch`: a clutch in parallel with a freewheel. ω_rel <= 0 locks
/// (any negative torque is carried); locked, it starts sliding forward when the transmitted
/// torque exceeds the clutch's breakaway torque; no backward sliding.
struct OneWayClutch {
  std::string name = "one_way_clutch";
  TimeTable mu_pos = {{0.0, 0.5}};
  double peak = 1, cgeo = 1, fn_max = 1;
  Signal f_normalized = 1.0;
};

/// What the four friction components become inside a Model (one state machine).
struct Friction {
  enum class Kind { bearing, brake, clutch, one_way_clutch };
  std::string name;
  Kind kind = Kind::bearing;
  TimeTable table;  ///< τ(ω) for a bearing, µ(ω) otherwise
  double peak = 1, cgeo = 1, fn_max = 1;
  Signal f_normalized = 1.0;
  Friction() = default;
  Friction(BearingFriction b);  // NOLINT: implicit by design
  Friction(Brake b);            // NOLINT
  Friction(Clutch c);           // NOLINT
  Friction(OneWayClutch c);     // NOLINT
  [[nodiscard]] double normal(double t) const;  ///< cgeo·fn (1 for a bearing) [m·N]
  [[nodiscard]] double sliding(double w_abs, double t) const;  ///< |τ| when sliding at |ω_rel|
  [[nodiscard]] double breakaway(double t) const;  ///< largest |τ| carried when locked
  void validate() const;
};

/// MSL `Sources.Speed` / `Sources.Position` (exact): prescribes ω_flange − ω_support = w(t)
/// with ω̇ = a(t) (give both; φ follows by integration from phi0).
struct Motion {
  std::string name = "speed";
  Signal w;   ///< [rad/s]
  Signal a;   ///< dw/dt [rad/s²]
};

}  // namespace phm::dynamics::rotational

#endif  // PHM_DYNAMICS_ROTATIONAL_COMPONENTS_HPP
