// phm::prognostics::WeibullModel — a reliability (survival) model of the training lifetimes.
#ifndef PHM_PROGNOSTICS_WEIBULL_HPP
#define PHM_PROGNOSTICS_WEIBULL_HPP

#include <phm/prognostics/degradation.hpp>

namespace phm::prognostics {

/// Maximum-likelihood Weibull fit (shape k, scale λ, location 0) of lifetimes, some right-censored.
struct WeibullFit {
  double shape = 1, scale = 1;
  Index iterations = 0;
  bool converged = false;
};

/**
 * @brief MLE of F(t) = 1 − exp(−(t/λ)^k) (Lawless 2003, §5.2): with failures F and all units A,
 *        λ^k = Σ_A t^k / |F| and k solves  Σ_A t^k ln t / Σ_A t^k − 1/k − (1/|F|) Σ_F ln t = 0,
 *        a monotone equation in k solved by safeguarded Newton iteration on ln k.
 *        Equals scipy.stats.weibull_min.fit(t, floc=0) without censoring.
 * @param censored per lifetime, true when the unit had not failed at that age (may be empty = none).
 * @throws phm::invalid_argument on non-positive/non-finite lifetimes or fewer than 2 failures.
 */
[[nodiscard]] WeibullFit fit_weibull(const Eigen::Ref<const Vector>& lifetimes, const std::vector<bool>& censored = {});

/**
 * @brief Weibull reliability model: RUL at age a has the conditional survival
 *        P(RUL > r | T > a) = exp(−((a + r)/λ)^k + (a/λ)^k), so its q-quantile is
 *        r_q = λ·((a/λ)^k − ln(1 − q))^{1/k} − a (closed form, no sampling). Observations only
 *        advance the age: the indicator value is ignored (a population model, the fallback when a unit has
 *        too little data for its indicator).
 */
struct WeibullOptions {};

class WeibullModel {
 public:
  using Options = WeibullOptions;
  WeibullModel() = default;
  explicit WeibullModel(WeibullFit fit) : fit_(fit) {}
  /// Lifetimes = the last time of each track (every track ran to failure).
  [[nodiscard]] static WeibullModel fit(const std::vector<DegradationTrack>& tracks, const Options& options = {});
  void update(double t, double /*indicator*/) { age_ = t; }
  void reset() { age_ = 0; }
  [[nodiscard]] double age() const noexcept { return age_; }
  [[nodiscard]] RulDistribution predict(const PredictSettings& settings) const;
  /// q-quantile of the RUL at the current age.
  [[nodiscard]] double rul_quantile(double q) const;
  [[nodiscard]] nlohmann::json to_json() const;
  [[nodiscard]] static WeibullModel from_json(const nlohmann::json& j);
  [[nodiscard]] static constexpr std::string_view name() noexcept { return "weibull"; }
  [[nodiscard]] const WeibullFit& parameters() const noexcept { return fit_; }

 private:
  WeibullFit fit_;
  double age_ = 0;
};

}  // namespace phm::prognostics

#endif  // PHM_PROGNOSTICS_WEIBULL_HPP
