#include <phm/features.hpp>

#include <catch2/catch.hpp>

#include <limits>

using phm::Index;
using phm::Matrix;
using phm::Vector;
using phm::features::Standardizer;

TEST_CASE("Standardizer: z-scores have zero mean and unit population variance", "[features][unit]") {
  phm::Rng rng(2);
  Matrix x(200, 3);
  for (Index i = 0; i < x.size(); ++i) x.data()[i] = 1e6 + 1e-3 * phm::standard_normal(rng);
  x.col(2).setConstant(5.0);  // zero spread: scale 1, maps to 0 (scikit-learn's rule)
  const Standardizer s = Standardizer::fit(x);
  const Matrix z = s.transform(x);
  // The mean itself is a double near 1e6 (ulp 1.2e-10 = 1.2e-7 scale units): z-means are zero to
  // that one ulp; a plain Σx/N mean would be off by ~sqrt(N) ulps more.
  CHECK(z.leftCols(2).colwise().mean().cwiseAbs().maxCoeff() < 1.2e-7);
  // Two-pass statistics on offset data: unit variance to ~1e-9 despite the 1e6 offset.
  CHECK(((z.leftCols(2).array().square().colwise().sum() / 200.0) - 1.0).abs().maxCoeff() < 1e-8);
  CHECK(s.scale()[2] == 1.0);
  CHECK(z.col(2).cwiseAbs().maxCoeff() == 0.0);
  CHECK((s.inverse_transform(z) - x).cwiseAbs().maxCoeff() < 1e-9);
  const Standardizer r = Standardizer::from_json(s.to_json());
  CHECK((r.transform(x) - z).cwiseAbs().maxCoeff() == 0.0);
  CHECK_THROWS_WITH(s.transform(Matrix(2, 2)), Catch::Contains("2 columns but the standardizer was fitted on 3"));
  CHECK_THROWS_AS(Standardizer::fit(Matrix(0, 3)), phm::invalid_argument);
}
