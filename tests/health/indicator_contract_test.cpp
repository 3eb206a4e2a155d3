// The IndicatorModel contract, one templated suite run over every implementation: GMM-NLL,
// Mahalanobis, and a user-defined indicator written here; plus the way a user type joins the
// library (make_indicator, register_indicator, indicator_from_json).
#include <catch2/catch.hpp>

#include <phm/core.hpp>
#include <phm/health.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <string_view>

namespace {

namespace hl = phm::health;
using phm::Index;
using phm::Matrix;
using phm::Vector;

// A user-defined indicator: the largest absolute z-score of a row against the healthy mean and
// standard deviation of each feature (an L∞ distance).
class MaxAbsZ {
 public:
  MaxAbsZ(Vector mean, Vector sd) : mean_(std::move(mean)), sd_(std::move(sd)) {}
  [[nodiscard]] static MaxAbsZ fit(const Eigen::Ref<const Matrix>& X) {
    const Vector mean = X.colwise().mean().transpose();
    const Vector sd = ((X.rowwise() - mean.transpose()).array().square().colwise().mean()).sqrt().transpose();
    return {mean, sd};
  }
  [[nodiscard]] Vector evaluate(const Eigen::Ref<const Matrix>& X) const {
    return ((X.rowwise() - mean_.transpose()).array().rowwise() / sd_.transpose().array()).abs().rowwise().maxCoeff();
  }
  [[nodiscard]] Index n_features() const { return mean_.size(); }
  [[nodiscard]] std::string_view name() const { return "max_abs_z"; }
  [[nodiscard]] nlohmann::json to_json() const {
    return {{"format", "test.max_abs_z"},
            {"mean", std::vector<double>(mean_.data(), mean_.data() + mean_.size())},
            {"sd", std::vector<double>(sd_.data(), sd_.data() + sd_.size())}};
  }
  [[nodiscard]] static MaxAbsZ from_json(const nlohmann::json& doc) {
    const auto m = doc.at("mean").get<std::vector<double>>();
    const auto s = doc.at("sd").get<std::vector<double>>();
    return {Eigen::Map<const Vector>(m.data(), static_cast<Index>(m.size())),
            Eigen::Map<const Vector>(s.data(), static_cast<Index>(s.size()))};
  }

 private:
  Vector mean_, sd_;
};

static_assert(hl::IndicatorModel<hl::GmmNllIndicator> && hl::IndicatorModel<hl::MahalanobisIndicator> &&
              hl::IndicatorModel<MaxAbsZ>);

// Healthy rows: two correlated clusters in 3-D (deterministic); faulty rows: the same shifted by 6 sd.
Matrix healthy_rows(Index n, std::uint64_t seed) {
  phm::Rng rng(seed);
  Matrix X(n, 3);
  for (Index i = 0; i < n; ++i) {
    const double a = phm::standard_normal(rng), b = phm::standard_normal(rng), c = phm::standard_normal(rng);
    const double centre = (i % 2 == 0) ? -2.0 : 2.0;
    X.row(i) << centre + a, 0.5 * a + 0.8 * b, 10.0 + 0.3 * c;
  }
  return X;
}

template <class H>
H fit_one(const Matrix& X) {
  if constexpr (std::is_same_v<H, hl::GmmNllIndicator>) {
    hl::GmmNllOptions o;
    o.select.k_max = 3;
    return H::fit(X, o);
  } else {
    return H::fit(X);
  }
}

}  // namespace

TEMPLATE_TEST_CASE("IndicatorModel contract", "[health][contract]", hl::GmmNllIndicator, hl::MahalanobisIndicator,
                   MaxAbsZ) {
  const Matrix healthy = healthy_rows(400, 7);
  const Matrix held_out = healthy_rows(200, 8);
  const TestType h = fit_one<TestType>(healthy);
  CHECK(h.n_features() == 3);
  CHECK(!std::string(h.name()).empty());

  SECTION("one finite HI per row; deterministic refit") {
    const Vector hi = h.evaluate(held_out);
    REQUIRE(hi.size() == held_out.rows());
    CHECK(hi.allFinite());
    CHECK(fit_one<TestType>(healthy).evaluate(held_out) == hi);
  }
  SECTION("larger is less healthy: rows shifted by 6 sd score above the healthy 99th percentile") {
    Vector hi = h.evaluate(held_out);
    std::sort(hi.begin(), hi.end());
    const double p99 = hi[static_cast<Index>(0.99 * static_cast<double>(hi.size()))];
    Matrix faulty = held_out;
    faulty.col(2).array() += 6.0 * 0.3;
    faulty.col(1).array() += 6.0;
    CHECK(h.evaluate(faulty).minCoeff() > p99);
  }
  SECTION("to_json / from_json reload scores the same bytes, directly and through indicator_from_json") {
    const nlohmann::json doc = h.to_json();
    REQUIRE(doc.contains("format"));
    REQUIRE(doc["format"].is_string());
    const TestType back = TestType::from_json(nlohmann::json::parse(doc.dump()));
    CHECK(back.evaluate(held_out) == h.evaluate(held_out));
    if constexpr (std::is_same_v<TestType, MaxAbsZ>) hl::register_indicator<MaxAbsZ>("test.max_abs_z");
    const auto any = hl::indicator_from_json(doc);
    CHECK(any->evaluate(held_out) == h.evaluate(held_out));
    CHECK(any->name() == h.name());
  }
  SECTION("through the HealthIndicator interface: the same numbers; a column mismatch is refused") {
    const std::unique_ptr<hl::HealthIndicator> any = hl::make_indicator(h);
    CHECK(any->n_features() == 3);
    CHECK(any->evaluate(held_out) == h.evaluate(held_out));
    CHECK(any->to_json() == h.to_json());
    CHECK_THROWS_WITH(any->evaluate(Matrix::Zero(4, 2)), Catch::Contains("has 2 columns"));
    Matrix bad = held_out.topRows(3);
    bad(1, 1) = std::nan("");
    CHECK_THROWS_AS(any->evaluate(bad), phm::invalid_argument);
  }
}

TEST_CASE("IndicatorModel: a user indicator through the library's reference and metrics", "[health][contract]") {
  const Matrix healthy = healthy_rows(400, 7);
  const std::unique_ptr<hl::HealthIndicator> any = hl::make_indicator(MaxAbsZ::fit(healthy));
  const Vector hi = any->evaluate(healthy);
  const hl::HealthReference ref = hl::HealthReference::from_healthy(hi);
  CHECK(ref.normalized_rul(ref.hi_h) == 1.0);
  CHECK(ref.normalized_rul(ref.hi_f) == 0.0);
  CHECK_THROWS_WITH(hl::register_indicator<MaxAbsZ>("phm.health.gmm_nll"), Catch::Contains("built-in format"));
  CHECK_THROWS_WITH(hl::indicator_from_json(nlohmann::json{{"format", "nobody.knows"}}),
                    Catch::Contains("unknown format \"nobody.knows\""));
}
