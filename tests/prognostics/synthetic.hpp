// Synthetic run-to-failure fleets with known failure times for the prognostics tests.
#ifndef PHM_TESTS_PROGNOSTICS_SYNTHETIC_HPP
#define PHM_TESTS_PROGNOSTICS_SYNTHETIC_HPP

#include <phm/prognostics.hpp>

#include <cmath>
#include <string>

namespace synthetic {

/// Unit u: health h(t) = exp(β_u t) − 1 grows until h = 4 (failure at T_u = ln 5 / β_u); features
/// f_up = 1 + h + noise, f_down = 10 − 2h + noise, f_noise = noise; one row every `dt`.
inline phm::prognostics::UnitHistory exponential_unit(const std::string& name, double beta, double dt, double noise,
                                                      std::uint64_t seed) {
  const double life = std::log(5.0) / beta;
  const auto n = static_cast<phm::Index>(std::floor(life / dt));
  phm::prognostics::UnitHistory u{name, phm::Vector(n), phm::Matrix(n, 3), true};
  phm::Rng rng(seed);
  for (phm::Index i = 0; i < n; ++i) {
    const double t = dt * static_cast<double>(i + 1);
    const double h = std::exp(beta * t) - 1.0;
    u.time[i] = t;
    u.features(i, 0) = 1.0 + h + noise * phm::standard_normal(rng);
    u.features(i, 1) = 10.0 - 2.0 * h + noise * phm::standard_normal(rng);
    u.features(i, 2) = noise * phm::standard_normal(rng);
  }
  return u;
}

/// A fleet of `units` units whose rates spread around β = 1/400 (lives ~ 400 ln 5 ≈ 644 time units).
inline phm::prognostics::Fleet exponential_fleet(int units, double noise, std::uint64_t seed, int first = 0) {
  phm::prognostics::Fleet fleet{{"f_up", "f_down", "f_noise"}, {}};
  for (int k = first; k < first + units; ++k) {
    const double beta = (1.0 / 400.0) * (0.8 + 0.4 * static_cast<double>((k * 7) % 11) / 10.0);
    fleet.units.push_back(exponential_unit("unit" + std::to_string(100 + k), beta, 5.0, noise,
                                           phm::derive_seed(seed, static_cast<std::uint64_t>(k))));
  }
  return fleet;
}

}  // namespace synthetic

#endif  // PHM_TESTS_PROGNOSTICS_SYNTHETIC_HPP
