#include <phm/features.hpp>
#include <phm/health.hpp>

#include <catch2/catch.hpp>

#include <cmath>

using phm::Index;
using phm::Matrix;
using phm::Vector;
using namespace phm::features;
using phm::health::component_centre_d2;
using phm::health::healthy_clusters;
using phm::health::HealthyClusters;

namespace {

Matrix cluster(Index n, double cx, double cy, std::uint64_t seed) {
  phm::Rng rng(seed);
  Matrix x(n, 2);
  for (Index i = 0; i < n; ++i) {
    x(i, 0) = cx + phm::standard_normal(rng);
    x(i, 1) = cy + 0.5 * phm::standard_normal(rng);
  }
  return x;
}

}  // namespace

TEST_CASE("healthy_clusters: BIC finds three separated clusters and their separations", "[health][property]") {
  Matrix x(900, 2);
  x << cluster(300, -6.0, 0.0, 1), cluster(300, 6.0, 0.0, 2), cluster(300, 0.0, 8.0, 3);
  phm::gmm::SelectOptions o;
  o.k_max = 5;
  const HealthyClusters c = healthy_clusters(x, o);
  CHECK(c.n_components == 3);
  REQUIRE(c.k.size() == 5);
  CHECK(c.bic[2] == *std::min_element(c.bic.begin(), c.bic.end()));
  // Closest pair: (−6, 0) vs (0, 8) or (6, 0) vs (0, 8): Δ = (6, 8) with Σ = diag(1, 0.25) → 36 + 256;
  // vs (−6,0)-(6,0): Δ = (12, 0) → 144. Sampling error of the fitted means/covariances: ~10 %.
  CHECK(c.min_separation == Approx(144.0).epsilon(0.15));
  CHECK(c.separation.diagonal().cwiseAbs().maxCoeff() == 0.0);
  // Every cluster centre lies inside the single-Gaussian 95 % threshold: the broad ellipse covers
  // the empty space between them (paper §4 (ii)).
  const MahalanobisModel md = MahalanobisModel::fit(x);
  const Vector centres = component_centre_d2(md, c.mixture);
  REQUIRE(centres.size() == 3);
  CHECK(centres.maxCoeff() < md.threshold(0.95));
}

TEST_CASE("healthy_clusters: one Gaussian stays one component", "[health][property]") {
  const Matrix x = cluster(500, 1.0, 2.0, 9);
  phm::gmm::SelectOptions o;
  o.k_max = 4;
  const HealthyClusters c = healthy_clusters(x, o);
  CHECK(c.n_components == 1);
  CHECK(std::isinf(c.min_separation));
}

TEST_CASE("MahalanobisModel: NLL equals that of a one-component phm::gmm fit", "[features][reference]") {
  // Free cross-module check: a K = 1 full GMM is N(μ, Σ_ML + reg·I), so −log p = ½ D² + ½ log det(2πΣ).
  Matrix x(400, 3);
  x << cluster(400, 1.0, -1.0, 5), cluster(400, 0.0, 0.0, 6).col(0);
  phm::gmm::FitOptions o;
  o.n_components = 1;
  o.reg_covar = 1e-6;
  const auto g = phm::gmm::fit(x, o);
  const MahalanobisModel md = MahalanobisModel::fit(x, {.regularization = 1e-6});
  const Vector nll_gmm = -g.model.score_samples(x);
  // Same parameters from two code paths (EM M-step vs direct moments): agreement to ~1e-12.
  CHECK(((md.negative_log_likelihood(x) - nll_gmm).array().abs() / nll_gmm.array().abs().max(1.0)).maxCoeff() < 1e-10);
}
