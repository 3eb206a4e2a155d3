// phm::prognostics: mixtures of RUL distributions, stacking weights, conformal interval calibration.
#include <phm/prognostics/ensemble.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <utility>

namespace phm::prognostics {

namespace {

struct Atom {
  double value, weight;
};

/// Quantile p of sorted weighted atoms by linear interpolation between mid-cumulative weights.
double atom_quantile(const std::vector<Atom>& atoms, const std::vector<double>& mid, double p) {
  if (p <= mid.front()) return atoms.front().value;
  if (p >= mid.back()) return atoms.back().value;
  const auto it = std::upper_bound(mid.begin(), mid.end(), p);
  const auto hi = static_cast<std::size_t>(it - mid.begin());
  const std::size_t lo = hi - 1;
  const double a = atoms[lo].value, b = atoms[hi].value;
  if (std::isinf(a) || std::isinf(b)) return std::isinf(a) || p > mid[lo] ? infinity : a;
  const double frac = (p - mid[lo]) / (mid[hi] - mid[lo]);
  return a + frac * (b - a);
}

}  // namespace

RulDistribution mix_rul_distributions(const std::vector<RulDistribution>& members, const std::vector<double>& weights,
                                      double age, const PredictSettings& settings) {
  constexpr const char* where = "phm::prognostics::mix_rul_distributions";
  PHM_CHECK(!members.empty() && members.size() == weights.size(), where, "need one weight per member (", members.size(),
            " members, ", weights.size(), " weights)");
  PHM_CHECK(settings.level > 0 && settings.level < 1 && settings.point_quantile > 0 && settings.point_quantile < 1,
            where, "level and point_quantile must lie in (0, 1)");
  const std::size_t k = members.front().quantiles.size();
  double total = 0;
  for (std::size_t m = 0; m < members.size(); ++m) {
    PHM_CHECK(k > 0 && members[m].quantiles.size() == k, where, "member ", m, " has a quantile grid of ",
              members[m].quantiles.size(), " entries, member 0 of ", k, " (both must be equal and > 0)");
    PHM_CHECK(weights[m] >= 0 && std::isfinite(weights[m]), where, "weight ", m, " is ", weights[m]);
    total += weights[m];
  }
  PHM_CHECK(total > 0, where, "the weights are all zero");
  std::vector<Atom> atoms;
  for (std::size_t m = 0; m < members.size(); ++m)
    if (weights[m] > 0)
      for (const double q : members[m].quantiles) atoms.push_back({q, weights[m] / total / static_cast<double>(k)});
  std::stable_sort(atoms.begin(), atoms.end(), [](const Atom& a, const Atom& b) { return a.value < b.value; });
  std::vector<double> mid(atoms.size());
  double cum = 0, finite_mass = 0, finite_sum = 0;
  for (std::size_t i = 0; i < atoms.size(); ++i) {
    mid[i] = cum + atoms[i].weight / 2;
    cum += atoms[i].weight;
    if (std::isfinite(atoms[i].value)) {
      finite_mass += atoms[i].weight;
      finite_sum += atoms[i].weight * atoms[i].value;
    }
  }
  RulDistribution d;
  d.level = settings.level;
  d.probability_beyond_horizon = std::max(0.0, 1.0 - finite_mass);
  d.mean = finite_mass > 0 ? finite_sum / finite_mass : infinity;
  d.lower = atom_quantile(atoms, mid, (1 - settings.level) / 2);
  d.upper = atom_quantile(atoms, mid, (1 + settings.level) / 2);
  d.median = atom_quantile(atoms, mid, 0.5);
  d.point = atom_quantile(atoms, mid, settings.point_quantile);
  const double beyond = std::isfinite(settings.horizon) ? std::max(0.0, settings.horizon - age) : infinity;
  if (std::isinf(d.point)) d.point = beyond;
  if (std::isinf(d.median)) {
    d.status = RulStatus::beyond_horizon;
    d.median = beyond;
    d.upper = infinity;
  }
  for (Index g = 0; g < settings.quantile_grid; ++g)
    d.quantiles.push_back(
        atom_quantile(atoms, mid, (static_cast<double>(g) + 0.5) / static_cast<double>(settings.quantile_grid)));
  return d;
}

double grid_density(const std::vector<double>& quantiles, double y, double bandwidth) {
  PHM_CHECK(bandwidth > 0 && !quantiles.empty(), "phm::prognostics::grid_density",
            "need a positive bandwidth and a non-empty grid (bandwidth ", bandwidth, ")");
  double sum = 0;
  for (const double q : quantiles)
    if (std::isfinite(q)) {
      const double z = (y - q) / bandwidth;
      sum += std::exp(-0.5 * z * z);
    }
  return sum / (static_cast<double>(quantiles.size()) * bandwidth * std::sqrt(2 * std::numbers::pi));
}

std::vector<double> stacking_weights(const Matrix& density, int iterations) {
  constexpr const char* where = "phm::prognostics::stacking_weights";
  PHM_CHECK(density.rows() > 0 && density.cols() > 0 && iterations > 0, where, "need rows, models and iterations");
  PHM_CHECK(density.allFinite() && (density.array() >= 0).all(), where, "densities must be finite and >= 0");
  const auto m = static_cast<std::size_t>(density.cols());
  std::vector<double> w(m, 1.0 / static_cast<double>(m));
  for (int it = 0; it < iterations; ++it) {
    std::vector<double> next(m, 0.0);
    double rows = 0;
    for (Index i = 0; i < density.rows(); ++i) {
      double mix = 0;
      for (std::size_t j = 0; j < m; ++j) mix += w[j] * density(i, static_cast<Index>(j));
      if (!(mix > 0)) continue;
      rows += 1;
      for (std::size_t j = 0; j < m; ++j) next[j] += w[j] * density(i, static_cast<Index>(j)) / mix;
    }
    if (rows == 0) break;  // no row informs the weights: keep them equal
    for (auto& v : next) v /= rows;
    w = std::move(next);
  }
  return w;
}

double IntervalCalibration::to_scale(double r) const { return kind == CalibrationKind::log ? std::log(r + shift) : r; }

double IntervalCalibration::from_scale(double g) const {
  return kind == CalibrationKind::log ? std::exp(g) - shift : g;
}

void IntervalCalibration::apply(double& lower, double& upper) const {
  if (kind == CalibrationKind::none) return;
  lower = std::isinf(offset) ? 0.0 : std::max(0.0, from_scale(to_scale(lower) - offset));
  if (std::isfinite(upper)) upper = std::isinf(offset) ? infinity : std::max(lower, from_scale(to_scale(upper) + offset));
}

IntervalCalibration calibrate_intervals(const std::vector<double>& lower, const std::vector<double>& upper,
                                        const std::vector<double>& truth, double level, CalibrationKind kind,
                                        double shift) {
  constexpr const char* where = "phm::prognostics::calibrate_intervals";
  PHM_CHECK(!truth.empty() && lower.size() == truth.size() && upper.size() == truth.size(), where,
            "need equal, non-empty lower, upper and truth (", lower.size(), ", ", upper.size(), ", ", truth.size(), ")");
  PHM_CHECK(level > 0 && level < 1, where, "level must be in (0, 1), got ", level);
  IntervalCalibration c{kind, 0.0, shift};
  if (kind == CalibrationKind::none) return c;
  PHM_CHECK(kind != CalibrationKind::log || (shift > 0 && std::isfinite(shift)), where,
            "the log scale needs a positive shift, got ", shift);
  std::vector<double> scores;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    PHM_CHECK(!std::isnan(lower[i]) && !std::isnan(upper[i]) && std::isfinite(truth[i]) && truth[i] >= 0, where,
              "row ", i, ": NaN bound or a truth that is not a finite RUL >= 0");
    const double gy = c.to_scale(truth[i]);
    scores.push_back(std::max(c.to_scale(lower[i]) - gy, gy - c.to_scale(upper[i])));  // upper = inf gives -inf
  }
  std::sort(scores.begin(), scores.end());
  const auto n = static_cast<double>(scores.size());
  const auto rank = static_cast<std::size_t>(std::ceil((n + 1) * level));  // 1-based
  c.offset = rank > scores.size() ? infinity : scores[rank - 1];
  if (std::isinf(c.offset) && c.offset < 0) c.offset = 0;  // every interval unbounded: nothing to calibrate
  return c;
}

}  // namespace phm::prognostics
