// phm::health indicators: GMM negative log-likelihood (Eq. (3) of the paper) and the
// one-Gaussian Mahalanobis baseline (paper §4), behind one interface.
#ifndef PHM_HEALTH_INDICATOR_HPP
#define PHM_HEALTH_INDICATOR_HPP

#include <phm/core.hpp>
#include <phm/features/mahalanobis.hpp>
#include <phm/features/standardizer.hpp>
#include <phm/gmm.hpp>

#include <nlohmann/json.hpp>

#include <concepts>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

namespace phm::health {

/**
 * @brief A health indicator fitted on healthy feature windows: HI(x) per row of X, larger is
 *        less healthy. X holds the *raw* features (N x d, rows are windows); an indicator that
 *        was fitted with standardisation applies its stored Standardizer first.
 */
class HealthIndicator {
 public:
  virtual ~HealthIndicator() = default;
  /// "gmm_nll" or "mahalanobis".
  [[nodiscard]] virtual std::string_view name() const noexcept = 0;
  /// HI of every row. @throws phm::invalid_argument on a column-count mismatch or non-finite X.
  [[nodiscard]] virtual Vector evaluate(const Eigen::Ref<const Matrix>& X) const = 0;
  /// Number of features the indicator expects.
  [[nodiscard]] virtual Index n_features() const noexcept = 0;
  /// {"format": "phm.health.<name>", "version": 1, "standardizer": {...} or null, ...}.
  [[nodiscard]] virtual nlohmann::json to_json() const = 0;
  /// The healthy-data scaler, when the indicator standardises.
  [[nodiscard]] const std::optional<features::Standardizer>& standardizer() const noexcept { return scaler_; }

 protected:
  HealthIndicator() = default;
  explicit HealthIndicator(std::optional<features::Standardizer> scaler) : scaler_(std::move(scaler)) {}
  /// Validated, standardised copy of X.
  [[nodiscard]] Matrix prepare(const Eigen::Ref<const Matrix>& X, const char* where) const;

  std::optional<features::Standardizer> scaler_;
};

/// Settings of GmmNllIndicator::fit(). Defaults: the reference scenario, docs/reference_scenario.md (standardise, full covariances,
/// K chosen by BIC over 1..8, 5 restarts, reg_covar 1e-6, seed 42).
struct GmmNllOptions {
  bool standardize = true;
  /// 0: choose K with gmm::select over `select`'s grid; > 0: fit exactly this K.
  Index n_components = 0;
  gmm::SelectOptions select{};
};

/**
 * @brief HI(x) = −log p(z), z the standardised x, p the GMM fitted on healthy windows
 *        (Eq. (3) of the paper; Yu 2011's "NLLP").
 */
class GmmNllIndicator final : public HealthIndicator {
 public:
  GmmNllIndicator(gmm::GaussianMixture model, std::optional<features::Standardizer> scaler);

  /// Fit the scaler (optional) and the mixture on the healthy rows of X.
  [[nodiscard]] static GmmNllIndicator fit(const Eigen::Ref<const Matrix>& X_healthy, const GmmNllOptions& options = {});

  [[nodiscard]] std::string_view name() const noexcept override { return "gmm_nll"; }
  [[nodiscard]] Vector evaluate(const Eigen::Ref<const Matrix>& X) const override { return evaluate(X, 1); }
  /// evaluate() on `threads` threads (0: all cores); the numbers do not depend on it.
  [[nodiscard]] Vector evaluate(const Eigen::Ref<const Matrix>& X, unsigned threads) const;
  [[nodiscard]] Index n_features() const noexcept override { return model_.n_features(); }
  /// {"format": "phm.health.gmm_nll", "version": 1, "standardizer": {...} or null, "gmm": {...}}:
  /// the one GMM model file of phm, written by `phm gmm fit` and `phm reproduce`.
  [[nodiscard]] nlohmann::json to_json() const override;
  /// Reads to_json() documents, and also a bare mixture ("phm.gmm", as `phm gmm fit` wrote before
  /// version 0.2, or a scikit-learn dump without "format") with an optional "standardizer" key.
  [[nodiscard]] static GmmNllIndicator from_json(const nlohmann::json& doc);

  [[nodiscard]] const gmm::GaussianMixture& model() const noexcept { return model_; }
  /// The BIC curve and chosen fit when K was selected (empty when K was fixed or loaded).
  [[nodiscard]] const std::optional<gmm::SelectionResult>& selection() const noexcept { return selection_; }
  /// EM outcome of the kept fit (when fitted here).
  [[nodiscard]] const std::optional<gmm::FitResult>& fit_result() const noexcept { return fit_; }

 private:
  gmm::GaussianMixture model_;
  std::optional<gmm::SelectionResult> selection_;
  std::optional<gmm::FitResult> fit_;
};

/// Settings of MahalanobisIndicator::fit().
struct MahalanobisOptions {
  bool standardize = true;
  /// 0: maximum-likelihood covariance (1/N, scikit-learn EmpiricalCovariance); 1: unbiased.
  int ddof = 0;
  /// Added to the covariance diagonal, as reg_covar in the GMM (so that a one-component GMM-NLL
  /// is exactly ½D² + const). Needed for the paper's features: peak_to_peak = max − min makes
  /// the raw covariance singular.
  double reg_covar = 1e-6;
};

/**
 * @brief HI(x) = D²(z) = (z − μ)ᵀ Σ⁻¹ (z − μ) for one Gaussian fitted on the healthy windows
 *        (the reference scenario's Mahalanobis baseline), computed as ‖L⁻¹(z − μ)‖² with Σ = L Lᵀ.
 */
class MahalanobisIndicator final : public HealthIndicator {
 public:
  /// @throws phm::invalid_argument when the covariance is not positive definite.
  MahalanobisIndicator(Vector mean, Matrix covariance, std::optional<features::Standardizer> scaler);

  /// @throws phm::invalid_argument on fewer than d + 1 rows or a singular healthy covariance.
  [[nodiscard]] static MahalanobisIndicator fit(const Eigen::Ref<const Matrix>& X_healthy,
                                                const MahalanobisOptions& options = {});

  [[nodiscard]] std::string_view name() const noexcept override { return "mahalanobis"; }
  [[nodiscard]] Vector evaluate(const Eigen::Ref<const Matrix>& X) const override;
  [[nodiscard]] Index n_features() const noexcept override { return model_.dimension(); }
  [[nodiscard]] nlohmann::json to_json() const override;
  [[nodiscard]] static MahalanobisIndicator from_json(const nlohmann::json& doc);

  [[nodiscard]] const Vector& mean() const noexcept { return model_.mean(); }
  [[nodiscard]] const Matrix& covariance() const noexcept { return model_.covariance(); }
  /// The one-Gaussian model of §4 that computes D² and the χ² threshold.
  [[nodiscard]] const features::MahalanobisModel& model() const noexcept { return model_; }
  /// χ²(d) quantile: the D² threshold with false-alarm rate 1 − p for known μ, Σ (reference scenario: p = 0.95).
  [[nodiscard]] double chi2_threshold(double p = 0.95) const;

 private:
  features::MahalanobisModel model_;  // D² and χ² from phm::features, one implementation of §4's baseline
};

/**
 * @brief What a health indicator is, as a value type: the extension point of phm::health.
 *
 * `H::fit(X_healthy)` fits on raw healthy feature rows; `h.evaluate(X)` returns HI per row (larger
 * is less healthy); `h.n_features()` the expected column count; `h.to_json()` a document with a
 * "format" string that `H::from_json(doc)` reads back to an indicator scoring the same bytes;
 * `h.name()` a short label. GmmNllIndicator and MahalanobisIndicator satisfy it; the contract test
 * tests/health/indicator_contract_test.cpp runs one suite over them and a user-defined indicator.
 * A user type joins the library through make_indicator() (the HealthIndicator interface the
 * pipeline, HealthReference and the metrics use) and register_indicator() (so that
 * indicator_from_json() reloads its files).
 */
template <class H>
concept IndicatorModel = std::copy_constructible<H> &&
    requires(const H& h, const Eigen::Ref<const Matrix>& X, const nlohmann::json& doc) {
      { H::fit(X) } -> std::same_as<H>;
      { h.evaluate(X) } -> std::convertible_to<Vector>;
      { h.n_features() } -> std::convertible_to<Index>;
      { h.name() } -> std::convertible_to<std::string_view>;
      { h.to_json() } -> std::convertible_to<nlohmann::json>;
      { H::from_json(doc) } -> std::same_as<H>;
    };

/// Reads one registered "format" into an indicator.
using IndicatorReader = std::function<std::unique_ptr<HealthIndicator>(const nlohmann::json&)>;

/**
 * @brief Teach indicator_from_json() a new "format" (thread-safe; a later registration of the same
 *        format replaces the earlier one). The built-in formats cannot be replaced.
 * @throws phm::invalid_argument on an empty format, a built-in format or an empty reader.
 */
void register_indicator_format(const std::string& format, IndicatorReader reader);

/// A value-type indicator behind the HealthIndicator interface (validation of X as the built-ins:
/// at least one row, the fitted column count, finite values, all checked before H sees X).
template <IndicatorModel H>
class IndicatorAdapter final : public HealthIndicator {
 public:
  explicit IndicatorAdapter(H indicator) : indicator_(std::move(indicator)) {}
  [[nodiscard]] std::string_view name() const noexcept override { return name_; }
  [[nodiscard]] Vector evaluate(const Eigen::Ref<const Matrix>& X) const override;
  [[nodiscard]] Index n_features() const noexcept override { return static_cast<Index>(indicator_.n_features()); }
  [[nodiscard]] nlohmann::json to_json() const override { return indicator_.to_json(); }
  [[nodiscard]] const H& get() const noexcept { return indicator_; }

 private:
  H indicator_;
  std::string name_{indicator_.name()};
};

/// `indicator` as a HealthIndicator (the built-ins are returned as themselves).
template <IndicatorModel H>
[[nodiscard]] std::unique_ptr<HealthIndicator> make_indicator(H indicator);

/// Register H's to_json() format with indicator_from_json(), reading it with H::from_json.
template <IndicatorModel H>
void register_indicator(const std::string& format);

/// An indicator from its JSON document (dispatch on "format": the built-ins, then the registered).
[[nodiscard]] std::unique_ptr<HealthIndicator> indicator_from_json(const nlohmann::json& doc);

}  // namespace phm::health

#include <phm/health/indicator_impl.hpp>

#endif  // PHM_HEALTH_INDICATOR_HPP
