// phm::features — fixed-length windows over a sampled signal (paper §4).
#ifndef PHM_FEATURES_WINDOWING_HPP
#define PHM_FEATURES_WINDOWING_HPP

#include <phm/core.hpp>

#include <Eigen/Core>

#include <cmath>
#include <cstdint>
#include <vector>

namespace phm::features {

/// What to do with the samples after the last full window.
enum class Remainder : std::uint8_t {
  drop,     ///< ignore them (default, reference scenario): every window has exactly `length` samples
  keep,     ///< one extra, shorter window over the tail (features of fewer samples)
  reject,   ///< throw phm::invalid_argument if the signal does not tile exactly
};

/**
 * @brief Where the windows lie on a signal of n samples.
 *
 * Window k covers samples [offset + k·hop, offset + k·hop + length). Defaults are the reference scenario's:
 * 100 samples (0.1 s at 1 kHz), hop 100 (no overlap), aligned to the first sample.
 * A hop smaller than the length gives overlapping windows; a larger one leaves gaps.
 * All quantities are sample counts; use from_seconds() for times.
 */
struct WindowOptions {
  Index length = 100;                     ///< samples per window (> 0)
  Index hop = 100;                        ///< samples between window starts (> 0)
  Index offset = 0;                       ///< first sample of the first window (>= 0)
  Remainder remainder = Remainder::drop;  ///< policy for a tail shorter than `length`

  /**
   * @brief Options from durations: length, hop and offset in seconds at sampling rate `fs` [Hz].
   * Each duration is rounded to the nearest whole sample.
   * @throws phm::invalid_argument if `fs` is not positive and finite, a duration is negative or
   *         non-finite, or length/hop round to zero samples.
   */
  [[nodiscard]] static WindowOptions from_seconds(double length_s, double hop_s, double fs, double offset_s = 0.0,
                                                  Remainder remainder = Remainder::drop);

  /// @throws phm::invalid_argument naming `where` if length or hop is not positive or offset is negative.
  void validate(const char* where) const;
};

/// Windows of one signal: start index and length of each (length < options.length only for a kept tail).
struct WindowLayout {
  std::vector<Index> starts;   ///< first sample of every window, increasing
  std::vector<Index> lengths;  ///< samples in every window (all equal unless Remainder::keep added a tail)

  [[nodiscard]] Index count() const noexcept { return static_cast<Index>(starts.size()); }
};

/**
 * @brief Number of full windows on a signal of `n` samples (the remainder is not counted).
 * @throws phm::invalid_argument if the options are invalid.
 */
[[nodiscard]] Index full_window_count(Index n, const WindowOptions& options);

/**
 * @brief Start and length of every window on a signal of `n` samples, following `options.remainder`.
 * @throws phm::invalid_argument if the options are invalid, the signal has no full window
 *         (n < offset + length) or Remainder::reject is set and samples are left over.
 */
[[nodiscard]] WindowLayout window_layout(Index n, const WindowOptions& options);

/// Read-only column view of the full windows: column k is window k (no copy; columns may overlap).
using WindowView = Eigen::Map<const Matrix, Eigen::Unaligned, Eigen::OuterStride<>>;

/**
 * @brief The full windows of `signal` as a length × count matrix view (column k = window k).
 *
 * No data are copied: column k starts at `signal.data() + offset + k·hop`. The view is valid
 * while `signal` lives and is not resized. Pass contiguous storage (a Vector, a segment or a Map):
 * an expression such as `a + b` would be evaluated into a temporary that dies with the call. A tail shorter than a window is never part of the
 * view (use window_layout() with Remainder::keep to reach it).
 * @throws phm::invalid_argument as window_layout() for Remainder::drop, or if the signal contains
 *         no full window.
 */
[[nodiscard]] WindowView windows(const Eigen::Ref<const Vector>& signal, const WindowOptions& options = {});

}  // namespace phm::features

#endif  // PHM_FEATURES_WINDOWING_HPP
