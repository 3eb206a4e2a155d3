// The input check of scoring (score_samples and the health indicator built on it): every
// non-finite entry is found wherever it lies, including in a block view with an outer stride,
// while the extreme finite doubles pass; GmmNllIndicator scores raw rows without a copy and gives
// exactly −score_samples.
#include <catch2/catch.hpp>

#include <phm/gmm.hpp>
#include <phm/health.hpp>

#include <cmath>
#include <limits>
#include <string>

using phm::Index;
using phm::Matrix;
using phm::Vector;
using namespace phm::gmm;

namespace {

GaussianMixture two_component_mixture() {
  Vector w(2);
  w << 0.3, 0.7;
  Matrix means(2, 3);
  means << 0.0, 1.0, -1.0, 2.0, 0.5, 0.0;
  Matrix c0 = Matrix::Identity(3, 3), c1 = 2.0 * Matrix::Identity(3, 3);
  c1(0, 1) = c1(1, 0) = 0.4;
  return {CovarianceType::full, w, means, {c0, c1}};
}

Matrix rows(Index n) {
  Matrix X(n, 3);
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < 3; ++j) X(i, j) = std::sin(0.37 * static_cast<double>(i * 3 + j + 1));
  return X;
}

}  // namespace

TEST_CASE("score_samples: a NaN or infinity anywhere is refused, naming its flat index", "[gmm][unit]") {
  const GaussianMixture m = two_component_mixture();
  const Matrix X = rows(1000);
  const double bad_values[] = {std::nan(""), std::numeric_limits<double>::infinity(),
                               -std::numeric_limits<double>::infinity()};
  for (const double bad : bad_values)
    for (const Index at : {Index{0}, Index{999}, Index{1000 + 517}, Index{2999}}) {
      Matrix Y = X;
      Y.reshaped()(at) = bad;
      CHECK_THROWS_WITH(m.score_samples(Y), Catch::Contains("non-finite") && Catch::Contains("flat index " + std::to_string(at)));
    }
  // A block of a taller matrix (outer stride 1000): the check walks the view, not the storage.
  Matrix tall = X;
  tall(700, 2) = std::nan("");  // outside the view: not an error
  const Eigen::Ref<const Matrix> top = tall.topRows(600);
  CHECK_NOTHROW(m.score_samples(top));
  tall(599, 2) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_WITH(m.score_samples(tall.topRows(600)), Catch::Contains("flat index " + std::to_string(2 * 600 + 599)));
}

TEST_CASE("score_samples: the extreme finite doubles pass the check", "[gmm][unit]") {
  const GaussianMixture m = two_component_mixture();
  Matrix X = rows(8);
  X(0, 0) = std::numeric_limits<double>::max();
  X(1, 1) = -std::numeric_limits<double>::max();
  X(2, 2) = std::numeric_limits<double>::denorm_min();
  X(3, 0) = -0.0;
  const Vector s = m.score_samples(X);
  CHECK(std::isinf(s(0)));  // density 0 at 1.8e308 from the means: -inf, a result and not an error
  CHECK(std::isinf(s(1)));
  for (Index i = 2; i < 8; ++i) CHECK(std::isfinite(s(i)));
}

TEST_CASE("GmmNllIndicator::evaluate: raw rows give exactly -score_samples; NaN refused", "[gmm][health][unit]") {
  const GaussianMixture m = two_component_mixture();
  const phm::health::GmmNllIndicator hi(m, std::nullopt);
  const Matrix X = rows(3000);
  const Vector expected = -m.score_samples(X);
  const Vector got = hi.evaluate(X, 1);
  REQUIRE(got.size() == expected.size());
  for (Index i = 0; i < got.size(); ++i) CHECK(got(i) == expected(i));  // bit-identical, not close
  const Matrix many = rows(250000);  // enough rows for score_samples to use the threads it is given
  CHECK(hi.evaluate(many, 3) == hi.evaluate(many, 1));
  Matrix Y = X;
  Y(1234, 1) = std::nan("");
  CHECK_THROWS_WITH(hi.evaluate(Y, 1), Catch::Contains("non-finite"));
  CHECK_THROWS_WITH(hi.evaluate(X.leftCols(2), 1), Catch::Contains("indicator was fitted on 3"));
}
