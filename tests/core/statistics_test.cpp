// Rank statistics: mid-ranks, the one Mann–Whitney AUC, Spearman — against hand-computed values.
#include <phm/core/error.hpp>
#include <phm/core/statistics.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "support/tolerance.hpp"

using phm::test::IsClose;

namespace {

phm::Vector vec(std::initializer_list<double> v) {
  phm::Vector out(static_cast<phm::Index>(v.size()));
  phm::Index i = 0;
  for (const double x : v) out[i++] = x;
  return out;
}

}  // namespace

TEST_CASE("mid_ranks: ties share the mean of their ranks (scipy rankdata 'average')", "[core][statistics]") {
  const phm::Vector r = phm::mid_ranks(vec({3, 1, 4, 1, 5, 9, 2, 6}));
  REQUIRE(r == vec({4, 1.5, 5, 1.5, 6, 8, 3, 7}));
  REQUIRE_THROWS_AS(phm::mid_ranks(vec({1, std::nan("")})), phm::invalid_argument);
}

TEST_CASE("rank_auc: P(positive > negative) + half the ties", "[core][statistics]") {
  // positives {2, 3, 5}, negatives {1, 3}: pairs (2>1) (3>1, 3=3) (5>1, 5>3) -> (1 + 1.5 + 2) / 6.
  REQUIRE(phm::rank_auc(vec({2, 3, 5}), vec({1, 3})) == 4.5 / 6.0);
  REQUIRE(phm::rank_auc(vec({10, 11}), vec({1, 2})) == 1.0);
  REQUIRE(phm::rank_auc(vec({1, 2}), vec({10, 11})) == 0.0);
  REQUIRE(phm::rank_auc(vec({1, 2}), vec({1, 2})) == 0.5);
  const double inf = std::numeric_limits<double>::infinity();
  REQUIRE(phm::rank_auc(vec({inf}), vec({1})) == 1.0);
  REQUIRE_THROWS_AS(phm::rank_auc(phm::Vector(0), vec({1})), phm::invalid_argument);
  REQUIRE_THROWS_AS(phm::rank_auc(vec({std::nan("")}), vec({1})), phm::invalid_argument);
}

TEST_CASE("spearman: Pearson of the mid-ranks", "[core][statistics]") {
  // Ranks of y = {4, 1.5, 5, 1.5, 6, 8, 3, 7} against 1..8: Sxy = 21, Sxx = 42, Syy = 41.5.
  const double expected = 21.0 / std::sqrt(42.0 * 41.5);
  REQUIRE(std::abs(phm::spearman_with_order(vec({3, 1, 4, 1, 5, 9, 2, 6})) - expected) <= 1e-15);
  REQUIRE_THAT(phm::spearman_with_order(vec({1, 5, 7, 100})), IsClose(1.0, {.abs = 1e-15, .rel = 0}));
  REQUIRE_THAT(phm::spearman_with_order(vec({4, 3, 2, 1})), IsClose(-1.0, {.abs = 1e-15, .rel = 0}));
  REQUIRE(phm::spearman(vec({1, 2, 3}), vec({2, 2, 2})) == 0.0);  // constant side: no trend
  REQUIRE_THROWS_AS(phm::spearman(vec({1, 2}), vec({1})), phm::invalid_argument);
  REQUIRE_THROWS_AS(phm::spearman_with_order(vec({1})), phm::invalid_argument);
}
