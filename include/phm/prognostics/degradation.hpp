// phm::prognostics degradation and reliability models. Every model satisfies the
// DegradationModel concept: fit on training tracks (priors from the units), update online one
// observation at a time, predict a RUL distribution, save/restore (prior and state) as JSON.
#ifndef PHM_PROGNOSTICS_DEGRADATION_HPP
#define PHM_PROGNOSTICS_DEGRADATION_HPP

#include <phm/core.hpp>
#include <phm/prognostics/rul_distribution.hpp>

#include <nlohmann/json.hpp>

#include <Eigen/Core>

#include <concepts>
#include <cstdint>
#include <string_view>
#include <vector>

namespace phm::prognostics {

/// One unit's indicator track: ages (strictly increasing, >= 0) and indicator values; for a
/// training unit the last age is its failure time.
struct DegradationTrack {
  Vector time;
  Vector value;
};

/// What predict() needs besides the model state.
struct PredictSettings {
  double level = 0.9;      ///< interval probability, in (0, 1)
  /// Failure threshold on the indicator: one value (fixed) or several, sampled uniformly (the
  /// training units' end-of-life values).
  std::vector<double> thresholds{1.0};
  double horizon = infinity;  ///< largest age the model predicts to; crossings later count as "never"
  Index samples = 2000;       ///< Monte-Carlo samples (models that sample)
  std::uint64_t seed = default_seed;
  /// RulDistribution::point is this quantile of the RUL distribution (0.5 = the median). Below 0.5 when
  /// a late prediction costs more than an early one (docs/prognostics.md §Point estimate).
  double point_quantile = 0.5;
  /// > 0: RulDistribution::quantiles holds the RUL quantiles at the probabilities (k + ½)/quantile_grid,
  /// k = 0 … quantile_grid − 1 (the mixture of the ensemble is built from them). 0: not computed.
  Index quantile_grid = 0;
};

/// Summary of RUL samples (+inf: no crossing before the horizon) at `age`: quantiles by linear
/// interpolation; status beyond_horizon when the median is +inf (then median = horizon − age). `point` is
/// the settings.point_quantile quantile (horizon − age when that quantile does not cross).
[[nodiscard]] RulDistribution summarize_rul_samples(std::vector<double> samples, double age,
                                                    const PredictSettings& settings);

/// The contract of every model (tests/prognostics/model_contract_test.cpp runs it over each one).
template <class M>
concept DegradationModel = requires(M m, const M cm, double t, double y, const PredictSettings& p,
                                    const nlohmann::json& j, const std::vector<DegradationTrack>& tracks) {
  typename M::Options;
  { M::fit(tracks, typename M::Options{}) } -> std::same_as<M>;
  m.update(t, y);        // one observation (age t, indicator y), in time order
  m.reset();             // back to the prior fitted on the training tracks
  { cm.age() } -> std::convertible_to<double>;
  { cm.predict(p) } -> std::same_as<RulDistribution>;
  { cm.to_json() } -> std::same_as<nlohmann::json>;  // prior + online state
  { M::from_json(j) } -> std::same_as<M>;
  { M::name() } -> std::convertible_to<std::string_view>;
};

/**
 * @brief Bayesian linear regression y = a + b·u + ε, ε ~ N(0, σ²), u = t / time_scale, with the
 *        conjugate normal prior (a, b) ~ N(μ₀, Σ₀) and known σ² (Bishop 2006, Eq. 3.49–3.51):
 *        Σ_n⁻¹ = Σ₀⁻¹ + XᵀX/σ², μ_n = Σ_n (Σ₀⁻¹ μ₀ + Xᵀy/σ²), X rows (1, u_i).
 *        The state is the sufficient statistics (n, Σu, Σu², Σy, Σuy), so an online sequence of
 *        updates equals the batch posterior exactly.
 */
class BayesianLine {
 public:
  BayesianLine() = default;
  BayesianLine(Eigen::Vector2d prior_mean, Eigen::Matrix2d prior_cov, double noise_var, double time_scale);
  void update(double t, double y);
  void reset();
  [[nodiscard]] Eigen::Vector2d mean() const;        ///< μ_n (in (a, b) per unit of u)
  [[nodiscard]] Eigen::Matrix2d covariance() const;  ///< Σ_n
  [[nodiscard]] double noise_var() const noexcept { return noise_var_; }
  [[nodiscard]] double time_scale() const noexcept { return time_scale_; }
  [[nodiscard]] const Eigen::Vector2d& prior_mean() const noexcept { return prior_mean_; }
  [[nodiscard]] const Eigen::Matrix2d& prior_cov() const noexcept { return prior_cov_; }
  [[nodiscard]] nlohmann::json to_json() const;
  [[nodiscard]] static BayesianLine from_json(const nlohmann::json& j, const char* where);
  /// Prior from per-unit least-squares fits of y_j(u) = a_j + b_j u: mean and covariance of the
  /// (a_j, b_j) plus `ridge`·I; σ² = pooled residual variance. @throws on < 2 tracks.
  [[nodiscard]] static BayesianLine from_tracks(const std::vector<Vector>& times, const std::vector<Vector>& ys,
                                                double time_scale, double ridge);

 private:
  Eigen::Vector2d prior_mean_ = Eigen::Vector2d::Zero();
  Eigen::Matrix2d prior_cov_ = Eigen::Matrix2d::Identity();
  double noise_var_ = 1, time_scale_ = 1;
  double n_ = 0, su_ = 0, suu_ = 0, sy_ = 0, suy_ = 0;
};

/// Sample of (a, b) ~ N(mean, cov) crossing times of a + b u = level (u in time_scale units),
/// shared by the two line models: t* = time_scale·(level − a)/b for b > 0, +inf otherwise.
[[nodiscard]] std::vector<double> line_crossing_rul(const BayesianLine& line, const std::vector<double>& levels,
                                                    double age, const PredictSettings& settings);

/**
 * @brief What the exponential and the linear degradation model share (CRTP base): a BayesianLine on a
 *        transformed observation g(y) = a + b t + ε, online updates, reset, and the RUL distribution of the
 *        line's crossing of the transformed thresholds h(D). `Derived` supplies
 *        `double observation(double y) const` (g, the regression target) and
 *        `double level(double threshold) const` (h, the crossing level of the mean path).
 *        Linear: g = h = identity. Exponential: g(y) = log(y − φ) + σ²/2, h(D) = log(D − φ).
 */
template <class Derived>
class ConjugateLineModel {
 public:
  void update(double t, double y) {
    line_.update(t, self().observation(y));
    age_ = t;
  }
  void reset() {
    line_.reset();
    age_ = 0;
  }
  [[nodiscard]] double age() const noexcept { return age_; }
  [[nodiscard]] const BayesianLine& line() const noexcept { return line_; }
  [[nodiscard]] RulDistribution predict(const PredictSettings& settings) const {
    std::vector<double> levels;
    for (const double d : settings.thresholds) levels.push_back(self().level(d));
    return summarize_rul_samples(line_crossing_rul(line_, levels, age_, settings), age_, settings);
  }

 protected:
  ConjugateLineModel() = default;
  /// {"age", "line"} of the document; the derived model adds its own keys.
  [[nodiscard]] nlohmann::json line_json() const { return {{"age", age_}, {"line", line_.to_json()}}; }
  void read_line_json(const nlohmann::json& j, const char* where);
  BayesianLine line_;
  double age_ = 0;

 private:
  [[nodiscard]] const Derived& self() const noexcept { return static_cast<const Derived&>(*this); }
};

/// Options of ExponentialDegradationModel::fit().
struct ExponentialOptions {
  double phi = std::numeric_limits<double>::quiet_NaN();  ///< NaN: maximum profile likelihood (see fit)
  double ridge = 1e-6;  ///< added to the prior covariance diagonal
};

/**
 * @brief Exponential degradation model (MATLAB Predictive Maintenance Toolbox
 *        `exponentialDegradationModel`): S(t) = φ + θ·exp(β t + ε − σ²/2), ε ~ N(0, σ²).
 *        log(S − φ) + σ²/2 = log θ + β t + ε is linear-Gaussian in (log θ, β): a BayesianLine.
 *        φ, when not given, maximises the profile likelihood −Σ log(S_i − φ) − (n/2) log σ̂²(φ) over
 *        φ = min − δ·range (δ from 1e-3 to 30, log grid), per-unit least-squares lines on log(S − φ); the mean path E[S] = φ + θ e^{βt} crosses the threshold D
 *        at t* = (log(D − φ) − log θ)/β (β > 0; never otherwise). The RUL distribution samples
 *        (log θ, β) from the posterior and D from the thresholds.
 */
class ExponentialDegradationModel : public ConjugateLineModel<ExponentialDegradationModel> {
 public:
  using Options = ExponentialOptions;
  [[nodiscard]] static ExponentialDegradationModel fit(const std::vector<DegradationTrack>& tracks,
                                                       const Options& options = {});
  [[nodiscard]] nlohmann::json to_json() const;
  [[nodiscard]] static ExponentialDegradationModel from_json(const nlohmann::json& j);
  [[nodiscard]] static constexpr std::string_view name() noexcept { return "exponential"; }
  [[nodiscard]] double phi() const noexcept { return phi_; }
  /// log(max(y − φ, floor)): the transformed observation.
  [[nodiscard]] double transform(double y) const noexcept;
  /// The regression target of update(): log(y − φ) + σ²/2 (E log(S − φ) = log θ + βt − σ²/2).
  [[nodiscard]] double observation(double y) const noexcept { return transform(y) + line_.noise_var() / 2; }
  /// The crossing level of the mean path φ + θe^{βt} = D on the line log θ + βt.
  [[nodiscard]] double level(double threshold) const noexcept { return transform(threshold); }

 private:
  double phi_ = 0, floor_ = 1e-9;
};

/// Options of LinearDegradationModel::fit().
struct LinearOptions {
  double ridge = 1e-6;
};

/**
 * @brief Linear degradation model S(t) = φ + θ t + ε, ε ~ N(0, σ²) (MATLAB
 *        `linearDegradationModel`), conjugate normal update of (φ, θ); crossing t* = (D − φ)/θ for θ > 0.
 */
class LinearDegradationModel : public ConjugateLineModel<LinearDegradationModel> {
 public:
  using Options = LinearOptions;
  [[nodiscard]] static LinearDegradationModel fit(const std::vector<DegradationTrack>& tracks,
                                                  const Options& options = {});
  [[nodiscard]] nlohmann::json to_json() const;
  [[nodiscard]] static LinearDegradationModel from_json(const nlohmann::json& j);
  [[nodiscard]] static constexpr std::string_view name() noexcept { return "linear"; }
  [[nodiscard]] double observation(double y) const noexcept { return y; }
  [[nodiscard]] double level(double threshold) const noexcept { return threshold; }
};

}  // namespace phm::prognostics

#endif  // PHM_PROGNOSTICS_DEGRADATION_HPP
