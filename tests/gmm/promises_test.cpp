// Documented GMM behaviours that had no test: a model file that gives only "precisions_" (the
// scikit-learn attribute) loads to the same densities; select() reports impossible candidates
// (K > N) as failed and chooses among the rest; its tie rule keeps the earlier grid point.
#include <phm/gmm.hpp>

#include <Eigen/LU>  // Matrix::inverse(), for the reference precisions
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cmath>

#include "support/tolerance.hpp"

using phm::test::IsClose;
using namespace phm::gmm;
using phm::Index;
using phm::Matrix;
using phm::Vector;

namespace {

nlohmann::json rows_json(const Matrix& m) {
  nlohmann::json a = nlohmann::json::array();
  for (Index i = 0; i < m.rows(); ++i) {
    nlohmann::json r = nlohmann::json::array();
    for (Index j = 0; j < m.cols(); ++j) r.push_back(m(i, j));
    a.push_back(r);
  }
  return a;
}

}  // namespace

TEST_CASE("from_json: a scikit-learn document with only precisions_ gives the same densities", "[gmm][unit]") {
  Vector w(2);
  w << 0.3, 0.7;
  Matrix mu(2, 2);
  mu << -1.0, 0.5, 2.0, -0.25;
  Matrix c0(2, 2), c1(2, 2);
  c0 << 1.5, 0.3, 0.3, 0.8;
  c1 << 0.4, -0.1, -0.1, 0.9;
  Matrix X(5, 2);
  X << 0, 0, -1, 0.5, 2, -0.25, 3, 3, -4, 1;
  for (const auto type : {CovarianceType::full, CovarianceType::tied, CovarianceType::diag, CovarianceType::spherical}) {
    INFO(to_string(type));
    std::vector<Matrix> cov;
    nlohmann::json precisions;
    // scikit-learn layouts of precisions_: full (K, d, d), tied (d, d), diag (K, d), spherical (K).
    switch (type) {
      case CovarianceType::full:
        cov = {c0, c1};
        precisions = {rows_json(c0.inverse()), rows_json(c1.inverse())};
        break;
      case CovarianceType::tied:
        cov = {c0};
        precisions = rows_json(c0.inverse());
        break;
      case CovarianceType::diag: {
        Matrix d(2, 2);
        d << 1.5, 0.8, 0.4, 0.9;
        cov = {d};
        precisions = rows_json(d.cwiseInverse());
        break;
      }
      case CovarianceType::spherical: {
        Matrix s(2, 1);
        s << 1.25, 0.5;
        cov = {s};
        precisions = {1 / 1.25, 1 / 0.5};
        break;
      }
    }
    const GaussianMixture truth(type, w, mu, cov);
    nlohmann::json doc = {{"covariance_type", std::string(to_string(type))}, {"weights_", {0.3, 0.7}},
                          {"means_", rows_json(mu)}, {"precisions_", precisions}};
    const GaussianMixture back = GaussianMixture::from_json(doc);
    const Vector a = truth.score_samples(X), b = back.score_samples(X);
    // Two routes to the same Cholesky factor (of Σ, of Σ⁻¹): agreement to 1e-13 relative.
    for (Index n = 0; n < X.rows(); ++n) CHECK_THAT(b[n], IsClose(a[n], {.rel = 1e-13}));
  }
}

TEST_CASE("select: impossible candidates are reported failed, the best is chosen among the others", "[gmm][unit]") {
  Matrix X(4, 1);
  X << 0.0, 0.1, 5.0, 5.2;
  SelectOptions o;
  o.k_min = 1;
  o.k_max = 6;  // K = 5, 6 exceed the 4 samples
  o.fit.n_init = 1;
  const SelectionResult r = select(X, o);
  REQUIRE(r.candidates.size() == 6);
  for (std::size_t i = 0; i < 6; ++i) {
    INFO("K = " << r.candidates[i].n_components);
    CHECK(r.candidates[i].n_components == static_cast<Index>(i + 1));
    if (i >= 4) {
      CHECK_FALSE(r.candidates[i].ok);
      CHECK_FALSE(r.candidates[i].error.empty());
    }
  }
  REQUIRE(r.candidates[r.best].ok);
  for (const auto& c : r.candidates)
    if (c.ok) CHECK(r.candidates[r.best].bic <= c.bic);
  CHECK(r.best_fit.model.n_components() == r.candidates[r.best].n_components);
  // Nothing fittable at all: a refusal, not a silent empty result.
  SelectOptions none = o;
  none.k_min = 5;
  CHECK_THROWS_AS(select(X, none), phm::invalid_argument);
}

TEST_CASE("select: equal criterion values keep the earlier grid point", "[gmm][unit]") {
  // One feature and K = 1: every covariance type is the same model (mean and variance, two
  // parameters) fitted in closed form, so the BICs tie; grid order decides.
  Matrix X(6, 1);
  X << 0.0, 0.5, 1.5, 2.0, 3.5, 4.0;
  for (const auto& types : {std::vector<CovarianceType>{CovarianceType::spherical, CovarianceType::diag},
                            std::vector<CovarianceType>{CovarianceType::diag, CovarianceType::spherical}}) {
    SelectOptions o;
    o.k_min = 1;
    o.k_max = 1;
    o.covariance_types = types;
    o.fit.n_init = 1;
    const SelectionResult r = select(X, o);
    REQUIRE(r.candidates.size() == 2);
    INFO("bic " << r.candidates[0].bic << " vs " << r.candidates[1].bic);
    REQUIRE(r.candidates[0].bic == r.candidates[1].bic);
    CHECK(r.best == 0);
    CHECK(r.best_fit.model.covariance_type() == types[0]);
  }
}
