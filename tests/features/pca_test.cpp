#include <phm/features.hpp>

#include "reference.hpp"

#include <catch2/catch.hpp>

#include <Eigen/QR>

#include <cmath>
#include <limits>

using phm::Index;
using phm::Matrix;
using phm::Vector;
using namespace phm::features;

TEST_CASE("Pca: matches scikit-learn 1.2.1 PCA(svd_solver='full') with its u-based signs", "[features][reference]") {
  const auto& ref = phm_test::features_reference().at("pca");
  const Matrix x = phm_test::to_matrix(ref.at("X"));
  const Pca p = Pca::fit(x, {.components = 0, .sign_rule = SignRule::largest_score_positive});
  REQUIRE(p.n_components() == 5);
  // Two SVD implementations (LAPACK gesdd vs Eigen BDCSVD) of a well-conditioned 60 × 5 matrix:
  // singular vectors agree to ~1e-13, the exact sign rule makes them equal, not just up to sign.
  CHECK(phm_test::max_rel_error(p.mean(), phm_test::to_vector(ref.at("mean"))) < 1e-14);
  CHECK(phm_test::max_rel_error(p.components(), phm_test::to_matrix(ref.at("components_u_based"))) < 1e-11);
  CHECK(phm_test::max_rel_error(p.explained_variance(), phm_test::to_vector(ref.at("explained_variance"))) < 1e-12);
  CHECK(phm_test::max_rel_error(p.explained_variance_ratio(), phm_test::to_vector(ref.at("explained_variance_ratio"))) <
        1e-13);
  CHECK(phm_test::max_rel_error(p.singular_values(), phm_test::to_vector(ref.at("singular_values"))) < 1e-12);
  CHECK(phm_test::max_rel_error(p.transform(x.topRows(5)), phm_test::to_matrix(ref.at("scores_u_based_first5"))) <
        1e-11);
}

TEST_CASE("Pca: default signs follow svd_flip(u_based_decision=False) (scikit-learn >= 1.5)", "[features][reference]") {
  const auto& ref = phm_test::features_reference().at("pca");
  const Matrix x = phm_test::to_matrix(ref.at("X"));
  const Pca p = Pca::fit(x);
  CHECK(phm_test::max_rel_error(p.components(), phm_test::to_matrix(ref.at("components_v_based"))) < 1e-11);
  for (Index c = 0; c < p.n_components(); ++c) {
    Index arg = 0;
    p.components().row(c).cwiseAbs().maxCoeff(&arg);
    CHECK(p.components()(c, arg) > 0.0);
  }
  // The default rule depends only on the axes: reversing the row order changes no sign.
  const Pca r = Pca::fit(x.colwise().reverse());
  CHECK((r.components() - p.components()).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("Pca: recovers the axes and variances of a data set with known covariance", "[features][reference]") {
  // 2d points ±s_i R e_i: mean 0, sample covariance R diag(2 s_i² / (2d − 1)) Rᵀ exactly.
  const Index d = 4;
  phm::Rng rng(3);
  Matrix g(d, d);
  for (Index i = 0; i < g.size(); ++i) g.data()[i] = phm::standard_normal(rng);
  const Matrix rot = Eigen::HouseholderQR<Matrix>(g).householderQ();
  const Vector s = (Vector(d) << 4.0, 3.0, 2.0, 0.5).finished();
  Matrix x(2 * d, d);
  for (Index i = 0; i < d; ++i) {
    x.row(2 * i) = s[i] * rot.col(i).transpose();
    x.row(2 * i + 1) = -s[i] * rot.col(i).transpose();
  }
  const Pca p = Pca::fit(x);
  const double n1 = static_cast<double>(2 * d - 1);
  for (Index i = 0; i < d; ++i) {
    CHECK(p.explained_variance()[i] == Approx(2.0 * s[i] * s[i] / n1).epsilon(1e-13));
    // Same axis up to sign: |<v_i, r_i>| = 1 to rounding.
    CHECK(std::abs(p.components().row(i).dot(rot.col(i))) == Approx(1.0).epsilon(1e-13));
  }
  CHECK(p.explained_variance_ratio().sum() == Approx(1.0).epsilon(1e-14));
  CHECK((p.components() * p.components().transpose() - Matrix::Identity(d, d)).cwiseAbs().maxCoeff() < 1e-14);
}

TEST_CASE("Pca: inverse_transform reconstructs, truncation keeps ratios of the full spectrum", "[features][unit]") {
  phm::Rng rng(9);
  Matrix x(50, 6);
  for (Index i = 0; i < x.size(); ++i) x.data()[i] = 3.0 + phm::standard_normal(rng);
  const Pca full = Pca::fit(x);
  CHECK((full.inverse_transform(full.transform(x)) - x).cwiseAbs().maxCoeff() < 1e-13);
  const Pca two = Pca::fit(x, {.components = 2});
  REQUIRE(two.n_components() == 2);
  CHECK(two.transform(x).cols() == 2);
  CHECK((two.explained_variance_ratio() - full.explained_variance_ratio().head(2)).cwiseAbs().maxCoeff() < 1e-15);
  CHECK(two.explained_variance_ratio().sum() < 1.0);
  // The truncated reconstruction error equals the dropped variance (N − 1)·Σ_{k>2} λ_k.
  const double err = (two.inverse_transform(two.transform(x)) - x).squaredNorm();
  CHECK(err == Approx(49.0 * full.explained_variance().tail(4).sum()).epsilon(1e-12));
}

TEST_CASE("Pca: JSON round trip and bad input", "[features][unit]") {
  phm::Rng rng(1);
  Matrix x(20, 3);
  for (Index i = 0; i < x.size(); ++i) x.data()[i] = phm::standard_normal(rng);
  const Pca p = Pca::fit(x);
  const Pca q = Pca::from_json(nlohmann::json::parse(p.to_json().dump()));
  CHECK((q.transform(x) - p.transform(x)).cwiseAbs().maxCoeff() == 0.0);
  CHECK(q.n_samples() == 20);
  CHECK_THROWS_WITH(Pca::fit(Matrix(1, 3)), Catch::Contains("at least 2 rows"));
  CHECK_THROWS_WITH(Pca::fit(x, {.components = 4}), Catch::Contains("components must be in [0, min(N, D) = 3]"));
  Matrix bad = x;
  bad(4, 1) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(Pca::fit(bad), Catch::Contains("non-finite"));
  CHECK_THROWS_WITH(p.transform(Matrix(2, 4)), Catch::Contains("4 columns but the PCA was fitted on 3"));
  CHECK_THROWS_WITH(Pca::from_json({{"format", "phm.gmm"}, {"version", 1}}), Catch::Contains("phm.pca"));
}
