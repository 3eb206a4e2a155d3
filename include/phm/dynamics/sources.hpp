// Signal sources of the drivetrain model: the Modelica Standard Library (MSL) blocks
// Blocks.Sources.Constant, Step, Ramp, Trapezoid, Pulse, Sine and ExpSine with MSL semantics, and a
// piecewise-linear time table. Each source knows its kinks (the instants where it or its
// derivative is discontinuous) so the integrator can stop exactly there.
#ifndef PHM_DYNAMICS_SOURCES_HPP
#define PHM_DYNAMICS_SOURCES_HPP

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

namespace phm::dynamics {

/// Smallest kink time strictly after `after` is searched with this relative slack, so that
/// a kink the integrator has just stopped at is not found again because of rounding.
inline constexpr double kink_slack = 1e-12;

namespace detail {
template <class Scalar>
[[nodiscard]] constexpr Scalar infinity() noexcept {
  return std::numeric_limits<Scalar>::infinity();
}
template <class Scalar>
[[nodiscard]] Scalar after_with_slack(Scalar after) noexcept {
  return after + static_cast<Scalar>(kink_slack) * std::max(Scalar(1), std::abs(after));
}
}  // namespace detail

/// MSL `Blocks.Sources.Constant`: y = value.
template <class Scalar = double>
struct Constant {
  Scalar value = 0;  ///< output [signal unit]
  [[nodiscard]] Scalar operator()(Scalar /*t*/) const noexcept { return value; }
  [[nodiscard]] Scalar next_kink(Scalar /*after*/) const noexcept { return detail::infinity<Scalar>(); }
};

/**
 * @brief MSL `Blocks.Sources.Trapezoid` .
 *
 * y = offset for t < start_time, and after `nperiod` periods when nperiod > 0 (nperiod < 0:
 * infinitely many, 0: none). Otherwise, with τ = time since the start of the current period:
 * amplitude·τ/rising for τ < rising, amplitude up to rising + width, a linear fall over
 * `falling`, then 0 until the period ends; offset is added to all of it.
 * The defaults are MSL's (amplitude 1, rising 0, width 0.5, falling 0, period 1); the paper's
 * drive is `paper_trapezoid()`.
 */
template <class Scalar = double>
struct Trapezoid {
  Scalar amplitude = 1;             ///< pulse height [signal unit, N·m for a torque]
  Scalar rising = 0;                ///< rise time [s], >= 0
  Scalar width = Scalar(0.5);       ///< duration of the flat top [s], >= 0
  Scalar falling = 0;               ///< fall time [s], >= 0
  Scalar period = 1;                ///< period [s], > 0 and >= rising + width + falling
  int nperiod = -1;                 ///< number of periods; < 0 means infinitely many
  Scalar offset = 0;                ///< added to the output [signal unit]
  Scalar start_time = 0;            ///< output is `offset` before this time [s]

  [[nodiscard]] Scalar operator()(Scalar t) const noexcept {
    if (t < start_time || nperiod == 0) return offset;
    const Scalar count = std::floor((t - start_time) / period);
    if (nperiod > 0 && count >= static_cast<Scalar>(nperiod)) return offset;
    const Scalar tau = t - start_time - count * period;
    if (tau < rising) return offset + amplitude * tau / rising;
    if (tau < rising + width) return offset + amplitude;
    if (tau < rising + width + falling) return offset + amplitude * (rising + width + falling - tau) / falling;
    return offset;
  }

  /// Smallest corner time t_k > after (k-th period start + {0, rising, rising+width,
  /// rising+width+falling}); +inf when there is none.
  [[nodiscard]] Scalar next_kink(Scalar after) const noexcept {
    const Scalar a = detail::after_with_slack(after);
    if (nperiod == 0) return detail::infinity<Scalar>();
    if (a < start_time) return start_time;
    const Scalar count = std::floor((a - start_time) / period);
    const Scalar corners[4] = {0, rising, rising + width, rising + width + falling};
    for (Scalar k = count - 1; k <= count + 1; k += 1) {
      if (nperiod > 0 && k > static_cast<Scalar>(nperiod)) break;
      for (const Scalar c : corners) {
        if (nperiod > 0 && k == static_cast<Scalar>(nperiod) && c > 0) break;
        const Scalar tk = start_time + k * period + c;
        if (tk > a) return tk;
      }
    }
    return detail::infinity<Scalar>();
  }
};

/// The paper's drive (§3.2): period 0.4 s, rising 0.05 s, width 0.15 s, falling 0.05 s,
/// amplitude 0.25 N·m, offset −0.125 N·m, start 0, repeating; y(0) = −0.125 N·m.
template <class Scalar = double>
[[nodiscard]] constexpr Trapezoid<Scalar> paper_trapezoid() noexcept {
  return Trapezoid<Scalar>{Scalar(0.25), Scalar(0.05), Scalar(0.15), Scalar(0.05), Scalar(0.4), -1, Scalar(-0.125), 0};
}

/// MSL `Blocks.Sources.Sine`: y = offset for t < start_time, else
/// offset + amplitude·sin(2π·frequency·(t − start_time) + phase).
template <class Scalar = double>
struct Sine {
  Scalar amplitude = 1;   ///< [signal unit]
  Scalar frequency = 1;   ///< [Hz]
  Scalar phase = 0;       ///< [rad]
  Scalar offset = 0;      ///< [signal unit]
  Scalar start_time = 0;  ///< [s]

  [[nodiscard]] Scalar operator()(Scalar t) const noexcept {
    if (t < start_time) return offset;
    return offset + amplitude * std::sin(2 * std::numbers::pi_v<Scalar> * frequency * (t - start_time) + phase);
  }
  [[nodiscard]] Scalar next_kink(Scalar after) const noexcept {
    return detail::after_with_slack(after) < start_time ? start_time : detail::infinity<Scalar>();
  }
};

/// MSL `Blocks.Sources.ExpSine`: y = offset for t < start_time, else offset +
/// amplitude·exp(−(t − start_time)·damping)·sin(2π·frequency·(t − start_time) + phase).
/// A negative `damping` gives a growing sine (the paper's Eq. (1) with damping = −k).
template <class Scalar = double>
struct ExpSine {
  Scalar amplitude = 1;   ///< [signal unit]
  Scalar frequency = 2;   ///< [Hz] (MSL default 2 Hz)
  Scalar phase = 0;       ///< [rad]
  Scalar damping = 1;     ///< [1/s]; negative values grow
  Scalar offset = 0;      ///< [signal unit]
  Scalar start_time = 0;  ///< [s]

  [[nodiscard]] Scalar operator()(Scalar t) const noexcept {
    if (t < start_time) return offset;
    const Scalar s = t - start_time;
    return offset + amplitude * std::exp(-s * damping) * std::sin(2 * std::numbers::pi_v<Scalar> * frequency * s + phase);
  }
  [[nodiscard]] Scalar next_kink(Scalar after) const noexcept {
    return detail::after_with_slack(after) < start_time ? start_time : detail::infinity<Scalar>();
  }
};

/// MSL `Blocks.Sources.Step`: y = offset for t < start_time, offset + height after (a jump,
/// i.e. a time event at start_time).
template <class Scalar = double>
struct Step {
  Scalar height = 1;      ///< [signal unit]
  Scalar offset = 0;      ///< [signal unit]
  Scalar start_time = 0;  ///< [s]
  [[nodiscard]] Scalar operator()(Scalar t) const noexcept { return t < start_time ? offset : offset + height; }
  [[nodiscard]] Scalar next_kink(Scalar after) const noexcept {
    return detail::after_with_slack(after) < start_time ? start_time : detail::infinity<Scalar>();
  }
};

/// MSL `Blocks.Sources.Ramp`: offset for t < start_time, a linear rise by `height` over
/// `duration` seconds, then offset + height.
template <class Scalar = double>
struct Ramp {
  Scalar height = 1;      ///< [signal unit]
  Scalar duration = 2;    ///< [s], >= 0 (MSL default 2)
  Scalar offset = 0;      ///< [signal unit]
  Scalar start_time = 0;  ///< [s]
  [[nodiscard]] Scalar operator()(Scalar t) const noexcept {
    if (t < start_time) return offset;
    if (t < start_time + duration) return offset + (t - start_time) * height / duration;
    return offset + height;
  }
  [[nodiscard]] Scalar next_kink(Scalar after) const noexcept {
    const Scalar a = detail::after_with_slack(after);
    if (a < start_time) return start_time;
    if (a < start_time + duration) return start_time + duration;
    return detail::infinity<Scalar>();
  }
};

/// MSL `Blocks.Sources.Pulse`: offset, plus `amplitude` during the first `width` percent of
/// every period from start_time on (nperiod < 0: infinitely many periods).
template <class Scalar = double>
struct Pulse {
  Scalar amplitude = 1;    ///< [signal unit]
  Scalar width = 50;       ///< [%] of the period, in (0, 100]
  Scalar period = 1;       ///< [s], > 0
  int nperiod = -1;        ///< number of periods; < 0 means infinitely many
  Scalar offset = 0;       ///< [signal unit]
  Scalar start_time = 0;   ///< [s]
  [[nodiscard]] Scalar operator()(Scalar t) const noexcept {
    if (t < start_time || nperiod == 0) return offset;
    const Scalar count = std::floor((t - start_time) / period);
    if (nperiod > 0 && count >= static_cast<Scalar>(nperiod)) return offset;
    const Scalar tau = t - start_time - count * period;
    return tau < period * width / 100 ? offset + amplitude : offset;
  }
  [[nodiscard]] Scalar next_kink(Scalar after) const noexcept {
    const Scalar a = detail::after_with_slack(after);
    if (nperiod == 0) return detail::infinity<Scalar>();
    if (a < start_time) return start_time;
    const Scalar count = std::floor((a - start_time) / period);
    for (Scalar k = count - 1; k <= count + 1; k += 1) {
      if (nperiod > 0 && k >= static_cast<Scalar>(nperiod)) break;
      for (const Scalar c : {Scalar(0), period * width / 100}) {
        const Scalar tk = start_time + k * period + c;
        if (tk > a) return tk;
      }
    }
    return detail::infinity<Scalar>();
  }
};

/// A time table [(t_0, v_0), (t_1, v_1), ...] with strictly increasing t_i: linear
/// interpolation inside, held constant outside (first value before t_0, last after t_n).
/// An empty table is the constant `empty_value`.
template <class Scalar = double>
[[nodiscard]] Scalar interpolate_time_table(const std::vector<std::array<Scalar, 2>>& table, Scalar t,
                                            Scalar empty_value = 1) noexcept {
  if (table.empty()) return empty_value;
  if (t <= table.front()[0]) return table.front()[1];
  if (t >= table.back()[0]) return table.back()[1];
  std::size_t hi = 1;
  while (table[hi][0] < t) ++hi;
  const auto& p = table[hi - 1];
  const auto& q = table[hi];
  return p[1] + (q[1] - p[1]) * (t - p[0]) / (q[0] - p[0]);
}

/// Next breakpoint of a time table strictly after `after` (+inf when none).
template <class Scalar = double>
[[nodiscard]] Scalar time_table_next_kink(const std::vector<std::array<Scalar, 2>>& table, Scalar after) noexcept {
  const Scalar a = detail::after_with_slack(after);
  for (const auto& row : table)
    if (row[0] > a) return row[0];
  return detail::infinity<Scalar>();
}

}  // namespace phm::dynamics

#endif  // PHM_DYNAMICS_SOURCES_HPP
