// Rank statistics (include/phm/core/statistics.hpp).
#include <phm/core/error.hpp>
#include <phm/core/statistics.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

namespace phm {

namespace {

void check_no_nan(const Eigen::Ref<const Vector>& v, const char* where, const char* name) {
  for (Index i = 0; i < v.size(); ++i) PHM_CHECK(!std::isnan(v[i]), where, name, "[", i, "] is NaN");
}

}  // namespace

Vector mid_ranks(const Eigen::Ref<const Vector>& values) {
  check_no_nan(values, "phm::mid_ranks", "values");
  const auto n = static_cast<std::size_t>(values.size());
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return values[static_cast<Index>(a)] < values[static_cast<Index>(b)]; });
  Vector rank(values.size());
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j < n && values[static_cast<Index>(order[j])] == values[static_cast<Index>(order[i])]) ++j;
    const double mid = 0.5 * static_cast<double>(i + 1 + j);  // ranks i+1 .. j
    for (std::size_t k = i; k < j; ++k) rank[static_cast<Index>(order[k])] = mid;
    i = j;
  }
  return rank;
}

double rank_auc(const Eigen::Ref<const Vector>& positives, const Eigen::Ref<const Vector>& negatives) {
  constexpr const char* where = "phm::rank_auc";
  PHM_CHECK(positives.size() > 0 && negatives.size() > 0, where, "both sets must be non-empty, got ",
            positives.size(), " positives and ", negatives.size(), " negatives");
  check_no_nan(positives, where, "positives");
  check_no_nan(negatives, where, "negatives");
  Vector pooled(positives.size() + negatives.size());
  pooled << positives, negatives;
  const double rank_sum = mid_ranks(pooled).head(positives.size()).sum();
  const auto np = static_cast<double>(positives.size());
  const auto nn = static_cast<double>(negatives.size());
  return (rank_sum - np * (np + 1.0) / 2.0) / (np * nn);
}

double spearman(const Eigen::Ref<const Vector>& x, const Eigen::Ref<const Vector>& y) {
  constexpr const char* where = "phm::spearman";
  PHM_CHECK(x.size() == y.size(), where, "x has ", x.size(), " values but y has ", y.size());
  PHM_CHECK(x.size() >= 2, where, "need at least 2 values, got ", x.size());
  check_no_nan(x, where, "x");
  check_no_nan(y, where, "y");
  const Vector rx = mid_ranks(x), ry = mid_ranks(y);
  const Vector dx = rx.array() - rx.mean(), dy = ry.array() - ry.mean();
  const double sxx = dx.squaredNorm(), syy = dy.squaredNorm();
  return sxx > 0 && syy > 0 ? dx.dot(dy) / std::sqrt(sxx * syy) : 0.0;
}

double spearman_with_order(const Eigen::Ref<const Vector>& y) {
  return spearman(Vector::LinSpaced(y.size(), 0.0, static_cast<double>(y.size() - 1)), y);
}

}  // namespace phm
