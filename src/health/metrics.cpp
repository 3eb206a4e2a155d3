// phm::health quality metrics (Coble & Hines 2009; ROC AUC).
#include <phm/health/metrics.hpp>
#include <phm/health/reference.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace phm::health {

namespace {

void check_sequences(const std::vector<Vector>& seqs, const char* where, Index min_length) {
  PHM_CHECK(!seqs.empty(), where, "need at least one sequence");
  for (std::size_t j = 0; j < seqs.size(); ++j) {
    PHM_CHECK(seqs[j].size() >= min_length, where, "sequence ", j, " has ", seqs[j].size(),
              " values, need at least ", min_length);
    check_all_finite(seqs[j], where, "sequence");
  }
}

double pearson(const Vector& a, const Vector& b) {
  const Vector da = a.array() - a.mean(), db = b.array() - b.mean();
  const double den = std::sqrt(da.squaredNorm() * db.squaredNorm());
  return den > 0 ? da.dot(db) / den : 0.0;  // a constant trajectory carries no trend
}

}  // namespace

double monotonicity(const std::vector<Vector>& sequences) {
  check_sequences(sequences, "phm::health::monotonicity", 2);
  double sum = 0.0;
  for (const Vector& x : sequences) {
    Index balance = 0;
    for (Index k = 0; k + 1 < x.size(); ++k) balance += (x[k + 1] > x[k]) - (x[k + 1] < x[k]);
    sum += std::abs(static_cast<double>(balance)) / static_cast<double>(x.size() - 1);
  }
  return sum / static_cast<double>(sequences.size());
}

double trendability(const std::vector<Vector>& sequences) {
  constexpr const char* where = "phm::health::trendability";
  check_sequences(sequences, where, 2);
  for (const Vector& x : sequences)
    PHM_CHECK(x.size() == sequences[0].size(), where, "all sequences must have the same length (got ", x.size(),
              " and ", sequences[0].size(), "); resample them first");
  if (sequences.size() == 1) return 1.0;
  double tr = 1.0;
  for (std::size_t j = 0; j < sequences.size(); ++j)
    for (std::size_t k = j + 1; k < sequences.size(); ++k) tr = std::min(tr, std::abs(pearson(sequences[j], sequences[k])));
  return tr;
}

double prognosability(const std::vector<Vector>& sequences) {
  check_sequences(sequences, "phm::health::prognosability", 1);
  const auto M = static_cast<Index>(sequences.size());
  if (M == 1) return 1.0;
  Vector last(M), range(M);
  for (Index j = 0; j < M; ++j) {
    const Vector& x = sequences[static_cast<std::size_t>(j)];
    last[j] = x[x.size() - 1];
    range[j] = std::abs(x[0] - x[x.size() - 1]);
  }
  const double sd = std::sqrt((last.array() - last.mean()).square().sum() / static_cast<double>(M - 1));
  const double mr = range.mean();
  if (!(mr > 0)) return 0.0;
  return std::exp(-sd / mr);
}

QualityMetrics quality_metrics(const Eigen::Ref<const Vector>& hi, const std::vector<int>& modes,
                               const std::vector<int>& order, const std::vector<int>& healthy_modes) {
  constexpr const char* where = "phm::health::quality_metrics";
  PHM_CHECK(hi.size() == static_cast<Index>(modes.size()), where, "hi has ", hi.size(), " values but modes has ",
            modes.size());
  PHM_CHECK(order.size() >= 2, where, "need at least 2 modes in the severity order, got ", order.size());
  std::vector<Vector> per_mode;
  Index shortest = std::numeric_limits<Index>::max();
  Vector medians(static_cast<Index>(order.size()));
  for (std::size_t i = 0; i < order.size(); ++i) {
    per_mode.push_back(select_modes(hi, modes, {order[i]}));
    PHM_CHECK(per_mode.back().size() > 0, where, "mode ", order[i], " has no rows");
    shortest = std::min(shortest, per_mode.back().size());
    medians[static_cast<Index>(i)] = median(per_mode.back());
  }
  std::vector<Vector> trajectories(static_cast<std::size_t>(shortest), Vector(static_cast<Index>(order.size())));
  for (Index j = 0; j < shortest; ++j)
    for (std::size_t i = 0; i < order.size(); ++i)
      trajectories[static_cast<std::size_t>(j)][static_cast<Index>(i)] = per_mode[i][j];
  QualityMetrics q;
  q.monotonicity = monotonicity(trajectories);
  q.trendability = trendability(trajectories);
  q.prognosability = prognosability(trajectories);
  q.median_monotonicity = monotonicity({medians});
  const Vector healthy = select_modes(hi, modes, healthy_modes);
  PHM_CHECK(healthy.size() > 0, where, "no rows carry one of the healthy mode labels");
  double sum = 0.0, mn = 1.0;
  int count = 0;
  for (int m : order) {
    if (std::find(healthy_modes.begin(), healthy_modes.end(), m) != healthy_modes.end()) continue;
    const double a = rank_auc(select_modes(hi, modes, {m}), healthy);
    sum += a;
    mn = std::min(mn, a);
    ++count;
  }
  q.mean_auc = count ? sum / count : 0.0;
  q.min_auc = count ? mn : 0.0;
  return q;
}

}  // namespace phm::health
