// Scale grids of phm::cwt. Scales are in seconds throughout (s = u_p / (2π f)).
#ifndef PHM_CWT_SCALES_HPP
#define PHM_CWT_SCALES_HPP

#include <phm/core.hpp>
#include <phm/cwt/wavelet.hpp>

namespace phm::cwt {

/// Frequencies [Hz] spaced `voices` per octave from `fmin` upwards, not exceeding `fmax`:
/// f_j = fmin·2^{j/voices}, j = 0 … ⌊voices·log2(fmax/fmin) + 1e-9⌋ (ascending).
/// Requires 0 < fmin ≤ fmax and voices > 0.
[[nodiscard]] Vector octave_frequencies(double fmin, double fmax, double voices);

/// Scales [s] of octave_frequencies(fmin, fmax, voices) for `wavelet` (ascending frequency,
/// hence descending scale). Requires fmax ≤ sampling_rate / 2 (Nyquist) as well.
[[nodiscard]] Vector scales_from_frequency_range(const Wavelet& wavelet, double fmin, double fmax, double voices,
                                                  double sampling_rate);

/// Torrence & Compo 1998 Eq. (9): s_j = s0·2^{j·dj}, j = 0 … count−1 (ascending scale).
[[nodiscard]] Vector power_scales(double s0, double dj, Index count);

/// Torrence & Compo 1998 Eq. (10): J + 1 with J = ⌊log2(N·δt/s0)/dj⌋, the number of scales
/// from s0 up to the signal duration N·δt (δt = 1/sampling_rate).
[[nodiscard]] Index tc98_scale_count(Index signal_length, double sampling_rate, double s0, double dj);

/// Peak frequencies [Hz] of `scales` [s] (Wavelet::peak_frequency / (2π s)).
[[nodiscard]] Vector frequencies_of(const Wavelet& wavelet, const Eigen::Ref<const Vector>& scales);

}  // namespace phm::cwt

#endif  // PHM_CWT_SCALES_HPP
