// pipeline::check_claims on hand-made Results: each claim's verdict at and around its threshold.
// GCC 12 at -O3 reports the shared_ptr inside a default Results (CwtOptions::wavelet) as maybe
// uninitialised when REQUIRE_THROWS destroys it; a false positive (the pointer is always set).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif
#include <phm/pipeline.hpp>

#include <catch2/catch.hpp>

namespace {

using phm::pipeline::ClaimThresholds;
using phm::pipeline::Results;

/// Modes with the given GMM-NLL mode medians (the first `healthy` are healthy), BIC choosing
/// K = `components`, held-out false alarms `false_alarm`, last mode predicted at `severe`.
Results make_results(const std::vector<double>& medians, std::size_t healthy, phm::Index components,
                     double false_alarm, double severe) {
  Results r;
  r.indicators.resize(2);
  r.indicators[0].tag = "gmm";
  r.indicators[1].tag = "mahalanobis";
  r.indicators[0].quality.min_auc = 0.9;  // the GMM separates better than one Gaussian
  r.indicators[1].quality.min_auc = 0.8;
  for (std::size_t k = 0; k < medians.size(); ++k) {
    phm::pipeline::ModeResult m;
    m.name = std::to_string(k);
    m.name.insert(m.name.begin(), 'M');  // (not "M" + ...: GCC 12 warns -Wrestrict on it)
    m.healthy = k < healthy;
    m.indicators.resize(2);
    m.indicators[0].median_hi = medians[k];
    m.sequence_target = phm::Vector::Constant(3, severe);
    m.median_prediction = m.median_test_prediction = severe;
    r.modes.push_back(m);
  }
  phm::gmm::Candidate c;
  c.n_components = components;
  r.selection.candidates = {c};
  r.mahalanobis_false_alarm = false_alarm;
  r.lstm_trained = true;
  return r;
}

}  // namespace

TEST_CASE("check_claims: all three reproduced on a clean run", "[pipeline][claims]") {
  const auto claims = phm::pipeline::check_claims(make_results({0, 0.1, 1, 2, 3}, 2, 3, 0.2, 0.42));
  REQUIRE(claims.size() == 3);
  for (const auto& c : claims) {
    INFO(c.claim << " -> " << c.measured);
    REQUIRE(c.reproduced);
  }
  REQUIRE_THAT(claims[0].measured, Catch::Contains("3 of 3 degraded modes") && Catch::Contains("= 1.000"));
}

TEST_CASE("check_claims: claim 1 needs every degraded mode above healthy and Spearman > min_spearman",
          "[pipeline][claims]") {
  // Healthy 0, degraded 3, 2, 1: all above, but ranks {1,4,3,2} against {1,2,3,4} give rho = 0.2.
  const auto weak = make_results({0, 3, 2, 1}, 1, 3, 0.2, 0.4);
  REQUIRE_FALSE(phm::pipeline::check_claims(weak)[0].reproduced);
  ClaimThresholds lenient;
  lenient.min_spearman = 0.19;
  REQUIRE(phm::pipeline::check_claims(weak, lenient)[0].reproduced);
  // A degraded mode at the healthy level fails whatever the trend.
  REQUIRE_FALSE(phm::pipeline::check_claims(make_results({0, 0, 1, 2}, 1, 3, 0.2, 0.4))[0].reproduced);
}

TEST_CASE("check_claims: claim 2 needs K >= min_components and a worse single Gaussian", "[pipeline][claims]") {
  const auto one_cluster = phm::pipeline::check_claims(make_results({0, 1, 2}, 1, 1, 0.2, 0.4))[1];
  REQUIRE_FALSE(one_cluster.reproduced);
  REQUIRE_THAT(one_cluster.reason, Catch::Contains("single cluster"));
  // Nominal false-alarm rate 5 %: the threshold is false_alarm_factor = 2 times it, 10 %.
  auto r = make_results({0, 1, 2}, 1, 2, 0.1001, 0.4);
  r.indicators[1].quality = r.indicators[0].quality;  // Mahalanobis as good as GMM-NLL
  REQUIRE(phm::pipeline::check_claims(r)[1].reproduced);
  r.mahalanobis_false_alarm = 0.0999;
  REQUIRE_FALSE(phm::pipeline::check_claims(r)[1].reproduced);
}

TEST_CASE("check_claims: claim 3 is the last mode's median prediction within the tolerance of 0.4",
          "[pipeline][claims]") {
  REQUIRE(phm::pipeline::check_claims(make_results({0, 1, 2}, 1, 2, 0.2, 0.49))[2].reproduced);
  REQUIRE_FALSE(phm::pipeline::check_claims(make_results({0, 1, 2}, 1, 2, 0.2, 0.55))[2].reproduced);
  ClaimThresholds th;
  th.severe_rul = 0.55;
  th.severe_rul_tolerance = 0.01;
  REQUIRE(phm::pipeline::check_claims(make_results({0, 1, 2}, 1, 2, 0.2, 0.55), th)[2].reproduced);
  auto no_lstm = make_results({0, 1, 2}, 1, 2, 0.2, 0.4);
  no_lstm.lstm_trained = false;
  const auto c = phm::pipeline::check_claims(no_lstm)[2];
  REQUIRE_FALSE(c.reproduced);
  REQUIRE(c.reason == "not run");
}

TEST_CASE("check_claims: refuses results without modes", "[pipeline][claims]") {
  REQUIRE_THROWS_AS(phm::pipeline::check_claims(Results{}), phm::invalid_argument);
}
