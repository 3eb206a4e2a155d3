// phm::prognostics run-to-failure indicators: robust scales, causal smoothing, fused weights.
#include <phm/health/metrics.hpp>
#include <phm/prognostics/indicator.hpp>

#include <algorithm>
#include <cmath>
#include <set>

namespace phm::prognostics {

double robust_median(std::vector<double> values) {
  const std::size_t n = values.size();
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(n / 2);
  std::nth_element(values.begin(), mid, values.end());
  if (n % 2 == 1) return *mid;
  const double upper = *mid;
  return 0.5 * (upper + *std::max_element(values.begin(), mid));
}

double quantile_with_infinity(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  const double pos = p * static_cast<double>(values.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  const double frac = pos - static_cast<double>(lo);
  if (std::isinf(values[hi]) && frac > 0) return values[hi];
  if (std::isinf(values[lo])) return values[lo];
  return values[lo] + frac * (values[hi] - values[lo]);
}

RobustScale RobustScale::fit(const Eigen::Ref<const Matrix>& X) {
  constexpr const char* where = "phm::prognostics::RobustScale::fit";
  PHM_CHECK(X.rows() > 0 && X.cols() > 0, where, "X must not be empty");
  check_all_finite(X.reshaped(), where, "X");
  RobustScale s{Vector(X.cols()), Vector(X.cols())};
  for (Index j = 0; j < X.cols(); ++j) {
    std::vector<double> col(X.col(j).begin(), X.col(j).end());
    const double med = robust_median(col);
    for (auto& v : col) v = std::abs(v - med);
    double scale = 1.4826 * robust_median(col);
    if (!(scale > 0)) scale = std::sqrt((X.col(j).array() - X.col(j).mean()).square().mean());
    if (!(scale > 1e-300)) scale = 1.0;
    s.location[j] = med;
    s.scale[j] = scale;
  }
  return s;
}

Matrix RobustScale::transform(const Eigen::Ref<const Matrix>& X) const {
  PHM_CHECK(X.cols() == location.size(), "phm::prognostics::RobustScale::transform", "X has ", X.cols(),
            " columns but the scale was fitted on ", location.size());
  return (X.rowwise() - location.transpose()).array().rowwise() / scale.transpose().array();
}

Vector moving_median(const Eigen::Ref<const Vector>& x, Index window) {
  PHM_CHECK(window >= 1, "phm::prognostics::moving_median", "window must be >= 1, got ", window);
  Vector y(x.size());
  // A sorted multiset of the trailing window: O(n log w).
  std::multiset<double> win;
  for (Index i = 0; i < x.size(); ++i) {
    win.insert(x[i]);
    if (i >= window) win.erase(win.find(x[i - window]));
    const auto n = win.size();
    auto it = win.begin();
    std::advance(it, static_cast<std::ptrdiff_t>((n - 1) / 2));
    y[i] = n % 2 == 1 ? *it : 0.5 * (*it + *std::next(it));
  }
  return y;
}

Vector ewma(const Eigen::Ref<const Vector>& x, double alpha) {
  PHM_CHECK(alpha > 0 && alpha <= 1, "phm::prognostics::ewma", "alpha must be in (0, 1], got ", alpha);
  Vector y(x.size());
  for (Index i = 0; i < x.size(); ++i) y[i] = i == 0 ? x[0] : alpha * x[i] + (1 - alpha) * y[i - 1];
  return y;
}

Vector smooth(const Eigen::Ref<const Vector>& x, const SmoothingOptions& options) {
  switch (options.kind) {
    case SmoothingKind::moving_median: return moving_median(x, options.window);
    case SmoothingKind::ewma: return ewma(x, options.ewma_alpha);
    case SmoothingKind::none: break;
  }
  return x;
}

Vector resample_life_fraction(const Eigen::Ref<const Vector>& time, const Eigen::Ref<const Vector>& x, Index points) {
  const Index n = time.size();
  PHM_CHECK(n >= 2 && x.size() == n && points >= 2, "phm::prognostics::resample_life_fraction",
            "need >= 2 matching rows and >= 2 points (rows ", n, ", values ", x.size(), ", points ", points, ")");
  Vector out(points);
  Index k = 0;
  const double t0 = time[0], span = time[n - 1] - time[0];
  for (Index p = 0; p < points; ++p) {
    const double t = t0 + span * static_cast<double>(p) / static_cast<double>(points - 1);
    while (k + 2 < n && time[k + 1] < t) ++k;
    const double f = std::clamp((t - time[k]) / (time[k + 1] - time[k]), 0.0, 1.0);
    out[p] = x[k] + f * (x[k + 1] - x[k]);
  }
  return out;
}

IndicatorQuality indicator_quality(const std::vector<Vector>& times, const std::vector<Vector>& series, Index points) {
  PHM_CHECK(!series.empty() && times.size() == series.size(), "phm::prognostics::indicator_quality",
            "need matching, non-empty lists of times and series");
  std::vector<Vector> resampled;
  resampled.reserve(series.size());
  for (std::size_t u = 0; u < series.size(); ++u) resampled.push_back(resample_life_fraction(times[u], series[u], points));
  IndicatorQuality q;
  q.monotonicity = health::monotonicity(series);
  q.trendability = health::trendability(resampled);
  q.prognosability = health::prognosability(series);
  q.criterion = (q.monotonicity + q.trendability + q.prognosability) / 3.0;
  return q;
}

namespace {

double trend_sign(const std::vector<Vector>& times, const std::vector<Matrix>& Z, Index j) {
  double total = 0;
  for (std::size_t u = 0; u < Z.size(); ++u) {
    const Vector t = times[u].array() - times[u].mean();
    const Vector z = Z[u].col(j).array() - Z[u].col(j).mean();
    const double denom = std::sqrt(t.squaredNorm() * z.squaredNorm());
    if (denom > 0) total += t.dot(z) / denom;
  }
  return total < 0 ? -1.0 : 1.0;
}

IndicatorQuality evaluate_weights(const std::vector<Vector>& times, const std::vector<Matrix>& Z, const Vector& w,
                                  const FusionOptions& options) {
  std::vector<Vector> series;
  series.reserve(Z.size());
  for (const auto& z : Z) series.push_back(smooth(z * w, options.smoothing));
  return indicator_quality(times, series, options.resample_points);
}

}  // namespace

FusionResult learn_fused_weights(const std::vector<Vector>& times, const std::vector<Matrix>& Z,
                                 const FusionOptions& options) {
  constexpr const char* where = "phm::prognostics::learn_fused_weights";
  PHM_CHECK(Z.size() >= 2 && times.size() == Z.size(), where, "need >= 2 units with times, got ", Z.size());
  const Index d = Z.front().cols();
  for (std::size_t u = 0; u < Z.size(); ++u)
    PHM_CHECK(Z[u].cols() == d && Z[u].rows() == times[u].size(), where, "unit ", u, " has mismatched rows/columns");
  Vector sign(d);
  for (Index j = 0; j < d; ++j) sign[j] = trend_sign(times, Z, j);
  FusionResult best{Vector::Zero(d), {}};
  best.quality.criterion = -1;
  for (Index j = 0; j < d; ++j) {  // the best single signed feature
    Vector w = Vector::Zero(d);
    w[j] = sign[j];
    const auto q = evaluate_weights(times, Z, w, options);
    if (q.criterion > best.quality.criterion) best = {w, q};
  }
  for (Index used = 1; used < std::min(options.max_features, d); ++used) {
    FusionResult round = best;
    for (Index j = 0; j < d; ++j) {
      if (best.weights[j] != 0) continue;
      for (const double rel : {0.5, 1.0, 2.0}) {
        Vector w = best.weights;
        w[j] = sign[j] * rel * best.weights.cwiseAbs().sum();
        w /= w.cwiseAbs().sum();
        const auto q = evaluate_weights(times, Z, w, options);
        if (q.criterion > round.quality.criterion + 1e-9) round = {w, q};
      }
    }
    if (round.quality.criterion <= best.quality.criterion) break;
    best = round;
  }
  best.weights /= best.weights.cwiseAbs().sum();
  return best;
}

}  // namespace phm::prognostics
