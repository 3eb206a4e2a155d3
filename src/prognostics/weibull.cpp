// phm::prognostics: Weibull maximum likelihood with right censoring, and the reliability model.
#include <phm/prognostics/weibull.hpp>

#include "json_util.hpp"

#include <algorithm>
#include <cmath>

namespace phm::prognostics {

namespace {

// g(k) = Σ_A t^k ln t / Σ_A t^k − 1/k − mean_F ln t: increasing in k, its root is the MLE.
// Powers are taken relative to the largest lifetime so that t^k cannot overflow.
struct ProfileEquation {
  Vector log_t;                 // ln(t / t_max)
  double mean_log_failures = 0;  // mean over failures of ln(t / t_max)
  double value(double k, double& derivative) const {
    const Vector w = (k * log_t.array()).exp();
    const double s0 = w.sum(), s1 = w.dot(log_t), s2 = (w.array() * log_t.array().square()).sum();
    derivative = s2 / s0 - (s1 / s0) * (s1 / s0) + 1.0 / (k * k);
    return s1 / s0 - 1.0 / k - mean_log_failures;
  }
};

}  // namespace

WeibullFit fit_weibull(const Eigen::Ref<const Vector>& lifetimes, const std::vector<bool>& censored) {
  constexpr const char* where = "phm::prognostics::fit_weibull";
  const Index n = lifetimes.size();
  PHM_CHECK(censored.empty() || censored.size() == static_cast<std::size_t>(n), where, "censored has ",
            censored.size(), " entries but there are ", n, " lifetimes");
  for (Index i = 0; i < n; ++i)
    PHM_CHECK(std::isfinite(lifetimes[i]) && lifetimes[i] > 0, where, "lifetime ", i, " must be positive, got ",
              lifetimes[i]);
  const double t_max = n > 0 ? lifetimes.maxCoeff() : 1.0;
  ProfileEquation g{(lifetimes.array() / t_max).log().matrix(), 0};
  Index failures = 0;
  for (Index i = 0; i < n; ++i)
    if (censored.empty() || !censored[static_cast<std::size_t>(i)]) {
      g.mean_log_failures += g.log_t[i];
      ++failures;
    }
  PHM_CHECK(failures >= 2, where, "need >= 2 failures, got ", failures);
  g.mean_log_failures /= static_cast<double>(failures);
  if (g.log_t.maxCoeff() - g.log_t.minCoeff() <= 1e-12) {
    // All lifetimes equal: the likelihood grows without bound as k → ∞, and Weibull(k, λ) tends to the
    // point mass at λ = t. Return that limit (a numerical outcome, not bad input).
    WeibullFit point;
    point.shape = infinity;
    point.scale = t_max;
    point.converged = true;
    point.point_mass = true;
    return point;
  }
  // Newton on x = ln k with a bracket [lo, hi] kept from the sign of g (g increases with k).
  WeibullFit fit;
  double lo = -20, hi = 20, x = 0;
  for (fit.iterations = 1; fit.iterations <= 200; ++fit.iterations) {
    double dg = 0;
    const double k = std::exp(x), gv = g.value(k, dg);
    (gv > 0 ? hi : lo) = x;
    double next = x - gv / (dg * k);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - x) < 1e-14 * std::max(1.0, std::abs(x))) {
      x = next;
      fit.converged = true;
      break;
    }
    x = next;
  }
  fit.shape = std::exp(x);
  const double mean_power = (fit.shape * g.log_t.array()).exp().sum() / static_cast<double>(failures);
  fit.scale = t_max * std::pow(mean_power, 1.0 / fit.shape);
  return fit;
}

WeibullModel WeibullModel::fit(const std::vector<DegradationTrack>& tracks, const Options&) {
  Vector life(static_cast<Index>(tracks.size()));
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    PHM_CHECK(tracks[k].time.size() > 0, "phm::prognostics::WeibullModel::fit", "track ", k, " is empty");
    life[static_cast<Index>(k)] = tracks[k].time[tracks[k].time.size() - 1];
  }
  return WeibullModel(fit_weibull(life));
}

double WeibullModel::rul_quantile(double q) const {
  const double k = fit_.shape, lambda = fit_.scale;
  if (std::isinf(k)) return std::max(0.0, lambda - age_);  // point mass at λ
  return lambda * std::pow(std::pow(age_ / lambda, k) - std::log1p(-q), 1.0 / k) - age_;
}

RulDistribution WeibullModel::predict(const PredictSettings& settings) const {
  PHM_CHECK(settings.level > 0 && settings.level < 1, "phm::prognostics::WeibullModel::predict",
            "level must be in (0, 1), got ", settings.level);
  RulDistribution d;
  d.level = settings.level;
  const double beyond = settings.horizon - age_;
  const auto capped = [&](double r) { return r > beyond ? infinity : r; };
  d.lower = capped(rul_quantile((1 - settings.level) / 2));
  d.upper = capped(rul_quantile((1 + settings.level) / 2));
  PHM_CHECK(settings.point_quantile > 0 && settings.point_quantile < 1, "phm::prognostics::WeibullModel::predict",
            "point_quantile must be in (0, 1), got ", settings.point_quantile);
  d.median = capped(rul_quantile(0.5));
  d.point = capped(rul_quantile(settings.point_quantile));
  if (std::isinf(d.point)) d.point = std::max(0.0, beyond);
  for (Index k = 0; k < settings.quantile_grid; ++k)
    d.quantiles.push_back(capped(rul_quantile((static_cast<double>(k) + 0.5) / static_cast<double>(settings.quantile_grid))));
  // Mean of the conditional law by the midpoint rule on 2000 quantiles (deterministic).
  double sum = 0;
  constexpr int grid = 2000;
  for (int i = 0; i < grid; ++i) sum += rul_quantile((i + 0.5) / grid);
  d.mean = sum / grid;
  if (std::isinf(fit_.shape)) {
    d.probability_beyond_horizon = settings.horizon < fit_.scale ? 1.0 : 0.0;
  } else {
    const double s_age = std::pow(age_ / fit_.scale, fit_.shape);
    d.probability_beyond_horizon =
        std::isfinite(beyond) ? std::exp(-std::pow(settings.horizon / fit_.scale, fit_.shape) + s_age) : 0.0;
  }
  if (std::isinf(d.median)) {
    d.status = RulStatus::beyond_horizon;
    d.median = std::max(0.0, beyond);
  }
  return d;
}

nlohmann::json WeibullModel::to_json() const {
  return {{"model", name()}, {"shape", detail::number_to_json(fit_.shape)}, {"scale", fit_.scale}, {"age", age_}};
}

WeibullModel WeibullModel::from_json(const nlohmann::json& j) {
  constexpr const char* where = "phm::prognostics::WeibullModel::from_json";
  WeibullFit f;
  f.shape = detail::read_number(j, "shape", where);
  f.scale = detail::read_number(j, "scale", where);
  PHM_CHECK(f.shape > 0 && f.scale > 0, where, "shape and scale must be positive");
  f.converged = true;
  f.point_mass = std::isinf(f.shape);
  WeibullModel m(f);
  m.age_ = detail::read_number(j, "age", where);
  return m;
}

}  // namespace phm::prognostics
