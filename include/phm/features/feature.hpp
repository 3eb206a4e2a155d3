// phm::features — the extension point for windowed features: the WindowFeature concept, the
// built-in features expressed through it, and extract_features(), which runs any number of them
// over the windows of a signal.
#ifndef PHM_FEATURES_FEATURE_HPP
#define PHM_FEATURES_FEATURE_HPP

#include <phm/core.hpp>
#include <phm/features/time_domain.hpp>
#include <phm/features/windowing.hpp>

#include <concepts>
#include <string>
#include <vector>

namespace phm::features {

/**
 * @brief A windowed feature: named values computed from one window of samples.
 *
 * `f.names()` lists the D column names (non-empty, unique); `f.compute(window)` returns D finite
 * values for any finite window of at least one sample, depending on the window only (no state,
 * the same bytes for the same window). The contract test tests/features/feature_contract_test.cpp
 * checks this for every implementation; examples/extending/ adds one in user code.
 */
template <class F>
concept WindowFeature = requires(const F& f, const Eigen::Ref<const Vector>& window) {
  { f.names() } -> std::convertible_to<std::vector<std::string>>;
  { f.compute(window) } -> std::convertible_to<Vector>;
};

/// The paper's eight time-domain features (§4): mean, rms, std, var, peak_to_peak, max, min,
/// crest_factor (definitions in FeatureSet).
struct TimeDomainFeatures {
  [[nodiscard]] std::vector<std::string> names() const;
  [[nodiscard]] Vector compute(const Eigen::Ref<const Vector>& window) const;
};

/// The shape statistics of FeatureSet: skewness, kurtosis, shape, impulse and clearance factors.
struct ShapeStatistics {
  [[nodiscard]] std::vector<std::string> names() const;
  [[nodiscard]] Vector compute(const Eigen::Ref<const Vector>& window) const;
};

/// The spectral features of FeatureSet: spectral centroid and band powers at `sampling_rate`.
struct SpectralFeatures {
  double sampling_rate = 1000.0;  ///< fs [Hz]
  std::vector<double> band_edges = FeatureSet{}.band_edges;  ///< increasing band edges [Hz]
  [[nodiscard]] std::vector<std::string> names() const;
  [[nodiscard]] Vector compute(const Eigen::Ref<const Vector>& window) const;
};

/**
 * @brief Every window of `signal` through `features...`, columns in argument order.
 *
 * The generic path for any WindowFeature (one compute() call per window and feature); the paper's
 * built-in set is also available through extract(), which batches the FFTs and is faster.
 * @throws phm::invalid_argument on an empty or non-finite signal, invalid options, no full window,
 *         no feature, duplicate column names, or a feature that returns the wrong number of
 *         values or a non-finite one (named with its window).
 */
template <WindowFeature... F>
[[nodiscard]] FeatureMatrix extract_features(const Eigen::Ref<const Vector>& signal, const WindowOptions& options,
                                             const F&... features);

}  // namespace phm::features

#include <phm/features/feature_impl.hpp>

#endif  // PHM_FEATURES_FEATURE_HPP
