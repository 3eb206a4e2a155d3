#include <phm/features.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "support/tolerance.hpp"

using phm::test::IsClose;

using phm::Index;
using phm::Matrix;
using phm::Vector;
using namespace phm::features;

namespace {

Matrix normal(Index n, Index d, double shift, std::uint64_t seed) {
  phm::Rng rng(seed);
  Matrix x(n, d);
  for (Index i = 0; i < x.size(); ++i) x.data()[i] = phm::standard_normal(rng);
  x.col(0).array() += shift;
  return x;
}

}  // namespace

TEST_CASE("rank_auc: closed cases and the Mann-Whitney definition", "[features][unit]") {
  const Vector lo = (Vector(3) << 1.0, 2.0, 3.0).finished();
  const Vector hi = (Vector(2) << 4.0, 5.0).finished();
  CHECK(rank_auc(hi, lo) == 1.0);
  CHECK(rank_auc(lo, hi) == 0.0);
  CHECK(rank_auc(lo, lo) == 0.5);  // all comparisons tie or cancel
  const Vector a = (Vector(3) << 0.5, 2.0, 2.0).finished();
  // Pairs (a_i > b_j) + ½ ties over 9 pairs, counted by hand: 0.5→0; 2.0→1 win + 1 tie, twice → 3/9.
  CHECK(rank_auc(a, lo) == Approx(3.0 / 9.0).epsilon(1e-15));
  CHECK_THROWS_WITH(rank_auc(Vector(), lo), Catch::Contains("non-empty"));
}

TEST_CASE("median: odd and even counts", "[features][unit]") {
  CHECK(median((Vector(3) << 3.0, 1.0, 2.0).finished()) == 2.0);
  CHECK(median((Vector(4) << 4.0, 1.0, 3.0, 2.0).finished()) == 2.5);
  CHECK_THROWS_AS(median(Vector()), phm::invalid_argument);
}

TEST_CASE("gaussian_fit_check: a Gaussian healthy set fits χ²(D), a bimodal one does not", "[features][property]") {
  const Matrix uni = normal(4000, 4, 0.0, 1);
  const GaussianFitCheck u = gaussian_fit_check(MahalanobisModel::fit(uni, {.regularization = 0.0}), uni);
  CHECK(u.mean_d2 == Approx(4.0).epsilon(1e-10));  // trace identity of the ML fit
  // KS distance of n = 4000 samples: ~1/sqrt(n) = 0.016 typical; 0.04 is beyond the 99.9 % point.
  CHECK(u.ks_statistic < 0.04);
  CHECK_THAT(u.exceedance, IsClose(0.05, {.abs = 0.012}));
  // Two well separated modes (±4 along x0): one Gaussian covers both with a broad covariance.
  Matrix bi(4000, 4);
  bi << normal(2000, 4, -4.0, 2), normal(2000, 4, 4.0, 3);
  const GaussianFitCheck b = gaussian_fit_check(MahalanobisModel::fit(bi), bi);
  // D² ≈ 1 + χ²(3) instead of χ²(4): KS ≈ 0.08 (numpy check), 4 typical KS sd above the Gaussian case.
  CHECK(b.ks_statistic > 0.06);
  CHECK(b.exceedance < 0.05);  // the broad covariance hides outliers: fewer alarms than nominal (≈ 0.04)
}

TEST_CASE("mode_separation: per-mode medians, exceedance and AUC against the reference", "[features][property]") {
  const Matrix healthy = normal(1000, 3, 0.0, 4);
  const Matrix held = normal(500, 3, 0.0, 5);
  const MahalanobisModel m = MahalanobisModel::fit(healthy);
  Matrix x(900, 3);
  x << normal(300, 3, 0.0, 6), normal(300, 3, 1.0, 7), normal(300, 3, 6.0, 8);
  std::vector<std::string> labels;
  for (const char* l : {"M0", "M5", "M9"}) labels.insert(labels.end(), 300, l);
  const auto s = mode_separation(m, x, labels, held);
  REQUIRE(s.size() == 3);
  CHECK(s[0].label == "M0");
  CHECK(s[0].count == 300);
  CHECK_THAT(s[0].auc_vs_reference, IsClose(0.5, {.abs = 0.06}));  // same distribution: AUC ≈ ½ (sd ≈ 0.02)
  CHECK_THAT(s[0].exceedance, IsClose(0.05, {.abs = 0.04}));
  CHECK(s[1].median_d2 > s[0].median_d2);
  CHECK(s[2].auc_vs_reference > 0.999);  // a 6σ shift is separated perfectly
  CHECK(s[2].exceedance > 0.99);
  CHECK(s[2].centroid_d2 == Approx(36.0).epsilon(0.15));  // (6 σ)² up to sampling error of the means
  CHECK_THAT(false_alarm_rate(m, held), IsClose(0.05, {.abs = 0.03}));
  CHECK_THROWS_WITH(mode_separation(m, x, {"M0"}, held), Catch::Contains("labels has 1 entries but X has 900 rows"));
}
