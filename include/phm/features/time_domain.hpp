// phm::features — per-window features of a signal: the paper's eight time-domain
// features (§4) and an opt-in extended set (shape statistics and spectral features).
#ifndef PHM_FEATURES_TIME_DOMAIN_HPP
#define PHM_FEATURES_TIME_DOMAIN_HPP

#include <phm/core.hpp>
#include <phm/features/windowing.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace phm::features {

/**
 * @brief Which features extract() computes, in this column order:
 *
 * 1. always, the paper's eight (§4; names and order of docs/reference_scenario.md):
 *    `mean`, `rms`, `std`, `var`, `peak_to_peak`, `max`, `min`, `crest_factor`;
 * 2. if `shape_statistics`: `skewness`, `kurtosis`, `shape_factor`, `impulse_factor`, `clearance_factor`;
 * 3. if `spectral`: `spectral_centroid`, then one `band_power_<lo>_<hi>_hz` per band.
 *
 * Definitions for a window x_1..x_L (population moments, 1/L, as the reference scenario fixes), μ = mean,
 * m_k = (1/L) Σ (x_i − μ)^k, peak = max |x_i|:
 * - rms = sqrt((1/L) Σ x_i²), std = sqrt(m_2), var = m_2, peak_to_peak = max − min,
 *   crest_factor = peak / rms;
 * - skewness = m_3 / m_2^{3/2} (scipy.stats.skew, bias=True); kurtosis = m_4 / m_2² (Pearson's, a
 *   normal distribution gives 3, as MATLAB's kurtosis; subtract 3 for scipy's Fisher default);
 * - shape_factor = rms / mean|x|, impulse_factor = peak / mean|x|,
 *   clearance_factor = peak / (mean sqrt|x|)²;
 * - spectral features use the one-sided power spectrum of the mean-removed window,
 *   P(f_k) = c_k |X_k|² / L² with X_k = Σ_n (x_n − μ) e^{−2πi kn/L}, f_k = k·fs/L, c_k = 2 except at
 *   DC and Nyquist (c = 1), so that Σ_k P(f_k) = var (Parseval). `band_power_<lo>_<hi>_hz` is the sum
 *   of P over lo ≤ f_k < hi (the last band also takes f_k = hi): the part of the variance in that band
 *   [signal unit²]. spectral_centroid = Σ f_k P(f_k) / Σ P(f_k) [Hz].
 *
 * Degenerate windows never produce NaN: a ratio whose denominator is zero (an all-zero window for
 * crest/shape/impulse/clearance factors and the centroid) is 0, and skewness and kurtosis of a window
 * whose variance is zero up to rounding (m_2 ≤ (64 ε peak)²) are 0.
 */
struct FeatureSet {
  bool shape_statistics = false;  ///< add skewness, kurtosis, shape, impulse and clearance factors
  bool spectral = false;          ///< add spectral centroid and band powers
  double sampling_rate = 1000.0;  ///< fs [Hz] for the spectral features (reference scenario: 1 kHz)
  /// Band edges [Hz], increasing; band j is [edges[j], edges[j+1]). Our choice (the paper has no
  /// spectral features): octave-like bands over 0–500 Hz, separating the 2.5 Hz trapezoid harmonics,
  /// the 10 Hz eccentricity and the ≈ 40 Hz torsional mode at 1 kHz sampling.
  std::vector<double> band_edges = {0.0, 25.0, 50.0, 100.0, 200.0, 500.0};

  /// The paper's eight features only (the default).
  [[nodiscard]] static FeatureSet paper() { return {}; }
  /// Everything: the eight, the shape statistics and the spectral features at `fs` [Hz]; the
  /// default band edges are kept if they fit below fs/2, otherwise octaves below fs/2 are used.
  [[nodiscard]] static FeatureSet extended(double fs = 1000.0);

  /// Column names, in order. @throws phm::invalid_argument if the set is invalid (see validate()).
  [[nodiscard]] std::vector<std::string> names() const;
  /// Number of features.
  [[nodiscard]] Index size() const;
  /// @throws phm::invalid_argument naming `where` if spectral features are requested with a
  ///         non-positive fs, fewer than two band edges, non-increasing or negative edges.
  void validate(const char* where) const;
};

/// Names of the paper's eight features, in the reference scenario's order.
[[nodiscard]] const std::vector<std::string>& paper_feature_names();

/// Features of every window of one signal: a table with one row per window.
struct FeatureMatrix {
  Matrix values;                    ///< N windows × D features
  std::vector<std::string> names;   ///< D column names
  std::vector<Index> starts;        ///< first sample of each window in the input signal
  std::vector<Index> lengths;       ///< samples in each window

  [[nodiscard]] Index rows() const noexcept { return values.rows(); }
  [[nodiscard]] Index cols() const noexcept { return values.cols(); }
  /// Column position of feature `name`. @throws phm::invalid_argument listing the names.
  [[nodiscard]] Index index_of(std::string_view name) const;
  /// Values of feature `name` over all windows (a copy).
  [[nodiscard]] Vector column(std::string_view name) const;
};

/**
 * @brief Features of each window of `signal` (paper §4), one row per window.
 *
 * Each window is read twice (a two-pass mean/variance with the compensating term of
 * Chan, Golub & LeVeque 1983, so offset signals lose no precision); the paper set costs a few
 * nanoseconds per sample and is memory-bandwidth bound. Spectral features cost O(log length) per
 * sample (one batched FFTW real-to-complex transform per chunk of windows).
 *
 * @param signal  samples of one channel (e.g. the load angular acceleration α [rad/s²])
 * @param options window length, hop, offset, remainder policy (reference scenario: 100, 100, 0, drop)
 * @param set     which features (default: the paper's eight)
 * @throws phm::invalid_argument on an empty or non-finite signal, invalid options, a signal with no
 *         full window, or an invalid feature set.
 */
[[nodiscard]] FeatureMatrix extract(const Eigen::Ref<const Vector>& signal, const WindowOptions& options = {},
                                    const FeatureSet& set = {});

/**
 * @brief Features of a single window (the same definitions as extract()).
 * @throws phm::invalid_argument if `window` is empty or non-finite or the set is invalid.
 */
[[nodiscard]] Vector window_features(const Eigen::Ref<const Vector>& window, const FeatureSet& set = {});

}  // namespace phm::features

#endif  // PHM_FEATURES_TIME_DOMAIN_HPP
