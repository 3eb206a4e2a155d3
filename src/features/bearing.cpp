// Bearing characteristic frequencies from geometry and shaft speed (phm/features/spectral.hpp).
#include <phm/features/spectral.hpp>

#include <cmath>
#include <numbers>

namespace phm::features {

void BearingGeometry::validate(const char* where) const {
  PHM_CHECK(balls > 0, where, "bearing balls must be > 0, got ", balls);
  PHM_CHECK(std::isfinite(ball_diameter) && ball_diameter > 0.0, where,
            "bearing ball_diameter must be positive and finite, got ", ball_diameter);
  PHM_CHECK(std::isfinite(pitch_diameter) && pitch_diameter > ball_diameter, where,
            "bearing pitch_diameter must be finite and larger than ball_diameter (", ball_diameter, "), got ",
            pitch_diameter);
  PHM_CHECK(std::isfinite(contact_angle_deg) && contact_angle_deg >= 0.0 && contact_angle_deg < 90.0, where,
            "bearing contact_angle_deg must be in [0, 90), got ", contact_angle_deg);
}

BearingFrequencies bearing_frequencies(const BearingGeometry& g, double shaft_hz) {
  constexpr const char* where = "phm::features::bearing_frequencies";
  g.validate(where);
  PHM_CHECK(std::isfinite(shaft_hz) && shaft_hz > 0.0, where, "shaft_hz must be positive and finite, got ",
            shaft_hz);
  const double r = g.ball_diameter / g.pitch_diameter * std::cos(g.contact_angle_deg * std::numbers::pi / 180.0);
  const double n = static_cast<double>(g.balls);
  BearingFrequencies f;
  f.ftf = shaft_hz / 2.0 * (1.0 - r);
  f.bpfo = n * shaft_hz / 2.0 * (1.0 - r);
  f.bpfi = n * shaft_hz / 2.0 * (1.0 + r);
  f.bsf = g.pitch_diameter / (2.0 * g.ball_diameter) * shaft_hz * (1.0 - r * r);
  return f;
}

}  // namespace phm::features
