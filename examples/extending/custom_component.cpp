// A user-defined component in user code, without editing phm: the torsional compliance of a
// harmonic drive with hysteresis, plugged into a phm::dynamics::rotational model through the
// ForceElement concept (a name, port names, evaluate(); optional internal states).
//
// Compliance (flexspline): τ = k1·Δ + k3·Δ³ + z + d·ω_rel with Δ = φ_b − φ_a (MSL sign convention),
// and z the hysteresis torque of a Dahl model, dz/dt = σ·ω_rel·(1 − (z/τ_h)·sign(ω_rel)), which
// saturates at ±τ_h and traces a loop in the torque–twist plane (Dahl 1968; the usual
// harmonic-drive model of Tuttle & Seering 1996 with the Dahl term for hysteresis).
//
//   custom_component [out.csv]   writes t, twist, torque of the compliance for a sine drive
#include <phm/dynamics.hpp>
#include <phm/io.hpp>

#include <array>
#include <cmath>
#include <iostream>
#include <numbers>
#include <string>
#include <string_view>

namespace rot = phm::dynamics::rotational;

/// The user's component: two flanges, one internal state (z).
struct HarmonicDriveCompliance {
  static constexpr std::array<std::string_view, 2> port_names{"flange_a", "flange_b"};
  static constexpr std::size_t state_count = 1;
  std::string name = "hd_compliance";
  double k1 = 5e3;      ///< linear stiffness [N·m/rad]
  double k3 = 2e8;      ///< cubic stiffening [N·m/rad³]
  double d = 0.5;       ///< viscous damping [N·m·s/rad]
  double sigma = 2e4;   ///< Dahl rest stiffness [N·m/rad]
  double tau_h = 2.0;   ///< hysteresis torque bound [N·m]

  [[nodiscard]] std::array<double, 1> initial_state() const { return {0.0}; }
  double evaluate(rot::ForceContext& x) const {
    const double twist = x.phi[1] - x.phi[0], w_rel = x.w[1] - x.w[0], z = x.z[0];
    const double sgn = w_rel > 0 ? 1.0 : (w_rel < 0 ? -1.0 : 0.0);
    x.dz[0] = sigma * w_rel * (1 - z / tau_h * sgn);
    const double tau = k1 * twist + k3 * twist * twist * twist + z + d * w_rel;
    x.torque[0] = tau;   // +tau on the shaft at flange_a
    x.torque[1] = -tau;  // −tau on the shaft at flange_b
    return tau;
  }
  /// Elastic energy of the spring part [J] (the hysteresis and the damper dissipate).
  [[nodiscard]] double stored_energy(const rot::ForceContext& x) const {
    const double twist = x.phi[1] - x.phi[0];
    return 0.5 * k1 * twist * twist + 0.25 * k3 * twist * twist * twist * twist;
  }
};
static_assert(rot::ForceElement<HarmonicDriveCompliance>);

int main(int argc, char** argv) {
  try {
    rot::Model m;
    auto motor_torque = m.add(rot::Torque{.name = "motor_torque", .tau = phm::dynamics::Sine<double>{0.5, 2.0, 0.0, 0.0, 0.0}});
    auto motor = m.add(rot::Inertia{.name = "motor", .J = 1e-4});
    auto gear = m.add(rot::IdealGear{.name = "wave_generator", .ratio = 100});
    auto output = m.add(rot::Inertia{.name = "output", .J = 1e-3});  // circular spline side (massive enough to be regular)
    auto hd = m.add(HarmonicDriveCompliance{});
    auto load = m.add(rot::Inertia{.name = "load", .J = 0.5});
    auto fixed = m.add(rot::Fixed{.name = "housing"});
    auto bearing = m.add(rot::Damper{.name = "load_bearing", .d = 2.0});
    m.connect(motor_torque.flange(), motor.a);
    m.connect(motor.b, gear.a);
    m.connect(gear.b, output.a);
    m.connect(output.b, hd.a);
    m.connect(hd.b, load.a);
    m.connect(load.b, bearing.a);
    m.connect(bearing.b, fixed.flange());
    rot::Options o;
    o.duration = 2;
    o.sample_rate = 2000;
    o.max_step = 1e-3;
    const rot::Result r = rot::simulate(m, o);
    const phm::Vector twist = r.column("load.phi") - r.column("output.phi");
    const phm::Vector tau = r.column("hd_compliance.tau");
    // Loop area ∮τ dΔ over the run: the energy the hysteresis and damping dissipated.
    double area = 0;
    for (phm::Index k = 1; k < tau.size(); ++k) area += 0.5 * (tau[k] + tau[k - 1]) * (twist[k] - twist[k - 1]);
    std::cout << "status " << phm::dynamics::to_string(r.status) << ", " << r.steps << " steps; peak twist "
              << twist.cwiseAbs().maxCoeff() << " rad, peak torque " << tau.cwiseAbs().maxCoeff()
              << " N·m, ∮τ dΔ = " << area << " J\n";
    if (argc > 1) {
      phm::io::Table t;
      t.add_column("t", r.t);
      t.add_column("twist", twist);
      t.add_column("torque", tau);
      phm::io::write_csv(argv[1], t);
    }
  } catch (const std::exception& e) {
    std::cerr << "custom_component: error: " << e.what() << '\n';
    return 1;
  }
}
