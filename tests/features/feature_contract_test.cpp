// The WindowFeature contract, one templated suite run over every implementation: the built-in
// time-domain, shape and spectral features, and a user-defined feature written here.
#include <catch2/catch.hpp>

#include <phm/features.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

namespace {

namespace ft = phm::features;
using phm::Index;
using phm::Vector;

// A user-defined feature: the zero-crossing rate of the mean-removed window (crossings per sample).
struct ZeroCrossingRate {
  [[nodiscard]] std::vector<std::string> names() const { return {"zero_crossing_rate"}; }
  [[nodiscard]] Vector compute(const Eigen::Ref<const Vector>& window) const {
    const double mean = window.mean();
    Index crossings = 0;
    for (Index i = 1; i < window.size(); ++i)
      if ((window[i - 1] - mean) * (window[i] - mean) < 0.0) ++crossings;
    return Vector::Constant(1, static_cast<double>(crossings) / static_cast<double>(window.size()));
  }
};

static_assert(ft::WindowFeature<ft::TimeDomainFeatures> && ft::WindowFeature<ft::ShapeStatistics> &&
              ft::WindowFeature<ft::SpectralFeatures> && ft::WindowFeature<ZeroCrossingRate>);
static_assert(!ft::WindowFeature<ft::FeatureSet>);

Vector test_signal(Index n) {
  Vector x(n);
  for (Index i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / 1000.0;
    x[i] = 3.0 + std::sin(2.0 * std::numbers::pi * 40.0 * t) + 0.4 * std::cos(2.0 * std::numbers::pi * 130.0 * t) +
           0.05 * std::sin(7.1 * static_cast<double>(i * i % 97));
  }
  return x;
}

}  // namespace

TEMPLATE_TEST_CASE("WindowFeature contract", "[features][contract]", ft::TimeDomainFeatures, ft::ShapeStatistics,
                   ft::SpectralFeatures, ZeroCrossingRate) {
  const TestType feature{};
  const std::vector<std::string> names = feature.names();
  REQUIRE(!names.empty());
  CHECK(std::set<std::string>(names.begin(), names.end()).size() == names.size());
  for (const auto& name : names) CHECK(!name.empty());

  const Vector x = test_signal(1000);
  SECTION("one finite value per name for windows of any length, including one sample") {
    for (const Index length : {Index{1}, Index{2}, Index{37}, Index{100}, Index{1000}}) {
      INFO("window length " << length);
      const Vector v = feature.compute(x.head(length));
      REQUIRE(v.size() == static_cast<Index>(names.size()));
      CHECK(v.allFinite());
    }
    const Vector zeros = Vector::Zero(100);
    CHECK(feature.compute(zeros).allFinite());
  }
  SECTION("a function of the window only: the same bytes twice, through a copy and through extract_features") {
    const Vector w = x.segment(200, 100);
    const Vector a = feature.compute(w);
    const TestType copy = feature;
    CHECK(copy.compute(w) == a);
    const ft::FeatureMatrix fm = ft::extract_features(x, {.length = 100, .hop = 100}, feature);
    REQUIRE(fm.rows() == 10);
    REQUIRE(fm.names == names);
    CHECK(fm.values.row(2).transpose() == a);
    CHECK(fm.starts[2] == 200);
  }
}

TEST_CASE("extract_features: the built-ins in a row reproduce extract(FeatureSet::extended())", "[features][contract]") {
  const Vector x = test_signal(1000);
  const ft::WindowOptions opts{.length = 100, .hop = 50};
  const ft::FeatureMatrix ref = ft::extract(x, opts, ft::FeatureSet::extended(1000.0));
  const ft::FeatureMatrix got =
      ft::extract_features(x, opts, ft::TimeDomainFeatures{}, ft::ShapeStatistics{}, ft::SpectralFeatures{});
  REQUIRE(got.names == ref.names);
  REQUIRE(got.rows() == ref.rows());
  CHECK(got.starts == ref.starts);
  // Statistics: the same code path, bit for bit. Spectral columns: one FFT per window instead of a
  // batch; FFTW may order the arithmetic differently, so 1e-12 relative to the variance.
  CHECK(got.values.leftCols(13) == ref.values.leftCols(13));
  const double scale = ref.values.col(3).maxCoeff();
  CHECK((got.values.rightCols(got.cols() - 13) - ref.values.rightCols(ref.cols() - 13)).cwiseAbs().maxCoeff() <=
        1e-12 * std::max(1.0, scale) * 500.0);
}

TEST_CASE("extract_features: user and built-in features side by side; bad features are rejected",
          "[features][contract]") {
  const Vector x = test_signal(500);
  const auto fm = ft::extract_features(x, {}, ft::TimeDomainFeatures{}, ZeroCrossingRate{});
  REQUIRE(fm.cols() == 9);
  CHECK(fm.names.back() == "zero_crossing_rate");
  // 40 Hz dominates: about 2·40/1000 crossings per sample (±2 crossings per window of 100).
  CHECK(std::abs(fm.column("zero_crossing_rate")[0] - 0.08) <= 0.021);
  CHECK_THROWS_WITH(ft::extract_features(x, {}, ZeroCrossingRate{}, ZeroCrossingRate{}),
                    Catch::Contains("duplicate feature name 'zero_crossing_rate'"));
  struct Short {
    std::vector<std::string> names() const { return {"a", "b"}; }
    Vector compute(const Eigen::Ref<const Vector>&) const { return Vector::Zero(1); }
  };
  CHECK_THROWS_WITH(ft::extract_features(x, {}, Short{}), Catch::Contains("returned 1 values for window 0"));
  struct NotFinite {
    std::vector<std::string> names() const { return {"nan"}; }
    Vector compute(const Eigen::Ref<const Vector>&) const { return Vector::Constant(1, std::nan("")); }
  };
  CHECK_THROWS_WITH(ft::extract_features(x, {}, NotFinite{}), Catch::Contains("is not finite"));
  CHECK_THROWS_AS(ft::extract_features(Vector(), {}, ZeroCrossingRate{}), phm::invalid_argument);
}
