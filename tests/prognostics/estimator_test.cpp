// RulEstimator end to end on synthetic fleets with known failure times: selection report, accuracy,
// JSON round trip, determinism over thread counts, statuses, user thresholds and bad input.
#include <phm/prognostics.hpp>

#include <catch2/catch.hpp>

#include "synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "support/tolerance.hpp"

using phm::test::IsClose;

namespace pr = phm::prognostics;
using Catch::Matchers::Contains;

namespace {

pr::RulEstimatorOptions small_options() {
  pr::RulEstimatorOptions o;
  o.samples = 500;
  o.baseline.fleet_scale = true;  // short baselines with a growing trend: per-unit MAD scales are noisy
  return o;
}

const pr::Fleet& training_fleet() {
  static const pr::Fleet fleet = synthetic::exponential_fleet(8, 0.05, 21);
  return fleet;
}

const pr::RulEstimator& fitted() {
  static const pr::RulEstimator estimator = pr::RulEstimator::fit(training_fleet(), small_options());
  return estimator;
}

// Score and coverage of `est` on 6 new units cut at 30, 60 and 90 % of their lives.
std::pair<double, double> evaluate(const pr::RulEstimator& est) {
  const auto test = synthetic::exponential_fleet(6, 0.05, 99, 20);
  std::vector<double> truth, pred, lo, hi;
  for (const auto& u : test.units)
    for (const double f : {0.3, 0.6, 0.9}) {
      const auto p = est.predict(u.prefix(static_cast<phm::Index>(f * static_cast<double>(u.rows()))), 0.9);
      truth.push_back(u.last_time() - p.time);
      pred.push_back(p.rul);
      lo.push_back(p.lower);
      hi.push_back(p.upper);
    }
  const auto map = [](const std::vector<double>& v) { return Eigen::Map<const phm::Vector>(v.data(), static_cast<phm::Index>(v.size())); };
  return {pr::phm2012_score(map(pred), map(truth)), pr::interval_coverage(map(lo), map(hi), map(truth))};
}

bool same(const std::vector<pr::RulPrediction>& a, const std::vector<pr::RulPrediction>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].rul != b[i].rul || a[i].lower != b[i].lower || a[i].upper != b[i].upper || a[i].status != b[i].status ||
        a[i].time != b[i].time || a[i].model != b[i].model)
      return false;
  return true;
}

}  // namespace

TEST_CASE("RulEstimator: leave-one-unit-out selection and accuracy on units with known lives", "[prognostics][estimator]") {
  const auto& est = fitted();
  const auto& report = est.selection_report();
  REQUIRE(report.models.size() == 5);
  const auto best = std::max_element(report.models.begin(), report.models.end(),
                                     [](const auto& a, const auto& b) { return a.criterion < b.criterion; });
  CHECK(report.chosen == best->model);
  CHECK(report.chosen == pr::to_string(est.model()));
  for (const auto& m : report.models) {
    CHECK(m.score > 0);
    CHECK(m.score <= 1);
    CHECK(m.true_rul.size() == 8 * 4);  // 8 folds x 4 cuts
  }
  // Measured 0.660 / 0.889 (16 of 18) with the particle filter chosen; the bounds leave room for other
  // (correct) choices but fail for a broken pipeline (a constant guess scores ~0.2 here).
  const auto [score, coverage] = evaluate(est);
  CHECK(score > 0.45);
  CHECK(coverage >= 0.75);
}

TEST_CASE("RulEstimator: JSON round trip predicts identically; same seed same bytes for any thread count",
          "[prognostics][estimator]") {
  const auto& est = fitted();
  const auto doc = est.to_json();
  CHECK(doc.at("format") == "phm.rul");
  CHECK(doc.at("version") == 1);
  const auto back = pr::RulEstimator::from_json(nlohmann::json::parse(doc.dump()));
  CHECK(back.to_json().dump() == doc.dump());
  CHECK(back.feature_names() == est.feature_names());
  const auto unit = synthetic::exponential_unit("probe", 1.0 / 380.0, 5.0, 0.05, 4242);
  CHECK(same(back.predict_all_times(unit, 0.8), est.predict_all_times(unit, 0.8)));
  auto o = small_options();
  o.threads = 2;
  CHECK(pr::RulEstimator::fit(training_fleet(), o).to_json().dump() == doc.dump());
  o.threads = 3;
  CHECK(pr::RulEstimator::fit(training_fleet(), o).to_json().dump() == doc.dump());
}

TEST_CASE("RulEstimator: predictions are causal; early rows are insufficient_data", "[prognostics][estimator]") {
  const auto& est = fitted();
  const auto unit = synthetic::exponential_unit("probe", 1.0 / 420.0, 5.0, 0.05, 77);
  const auto all = est.predict_all_times(unit, 0.9);
  REQUIRE(all.size() == static_cast<std::size_t>(unit.rows()));
  CHECK(all.front().status == pr::RulStatus::insufficient_data);
  CHECK(all.front().model == "weibull");
  CHECK(std::isnan(all.front().indicator));
  for (const phm::Index n : {phm::Index{2}, phm::Index{40}, unit.rows() / 2, unit.rows() - 1}) {
    const auto p = est.predict(unit.prefix(n), 0.9);
    const auto& q = all[static_cast<std::size_t>(n - 1)];
    CHECK(p.rul == q.rul);
    CHECK(p.upper == q.upper);
    CHECK(p.status == q.status);
  }
  CHECK(all.back().status == pr::RulStatus::ok);
  const auto indicator = est.indicator(unit);
  CHECK_THAT(indicator[indicator.size() - 1], IsClose(all.back().indicator, {.abs = 0, .rel = 0}));
}

TEST_CASE("RulEstimator: already_failed past every threshold; beyond_horizon when nothing grows", "[prognostics][estimator]") {
  const auto& est = fitted();
  // A unit that keeps degrading to h = 12 (three times the failure level).
  auto unit = synthetic::exponential_unit("worn", 1.0 / 400.0, 5.0, 0.05, 5);
  unit.features.col(0) = (1.0 + 3.0 * (unit.features.col(0).array() - 1.0)).matrix();
  unit.features.col(1) = (10.0 - 3.0 * (10.0 - unit.features.col(1).array())).matrix();
  const auto p = est.predict(unit, 0.9);
  CHECK(p.status == pr::RulStatus::already_failed);
  CHECK(p.rul == 0);
  CHECK(p.upper == 0);
  // A unit whose features never move: linear model, no crossing within the horizon.
  auto o = small_options();
  o.model = pr::ModelKind::linear;
  const auto linear = pr::RulEstimator::fit(training_fleet(), o);
  pr::UnitHistory flat{"flat", phm::Vector::LinSpaced(400, 5, 2000), phm::Matrix(400, 3), false};
  phm::Rng rng(1);
  for (phm::Index i = 0; i < flat.features.size(); ++i) flat.features.data()[i] = 0.05 * phm::standard_normal(rng);
  flat.features.col(0).array() += 1.0;
  flat.features.col(1).array() += 10.0;
  const auto q = linear.predict(flat, 0.9);
  CHECK(q.status == pr::RulStatus::beyond_horizon);
  CHECK(std::isinf(q.upper));
  CHECK(q.model == "linear");
}

TEST_CASE("RulEstimator: a user limit on a named raw feature", "[prognostics][estimator]") {
  auto o = small_options();
  o.model = pr::ModelKind::exponential;
  o.threshold.learned = false;
  o.threshold.feature = "f_up";
  o.threshold.value = 5.0;  // f_up = 1 + h reaches 5 at failure (h = 4)
  const auto est = pr::RulEstimator::fit(training_fleet(), o);
  CHECK(est.threshold() == 5.0);
  const auto unit = synthetic::exponential_unit("probe", 1.0 / 400.0, 5.0, 0.05, 8);
  const auto p = est.predict(unit.prefix(unit.rows() * 3 / 4), 0.9);
  const double truth = unit.last_time() - p.time;
  CHECK(p.status == pr::RulStatus::ok);
  CHECK(std::abs(p.rul - truth) <= 0.2 * truth);  // measured: 11.8 of 160 late (7 %)
  CHECK(p.lower < p.rul);  // (the exponential model's 90 % interval is too narrow here: [169, 190] for 160)
  CHECK(p.rul < p.upper);
  CHECK(est.to_json().at("indicator").at("feature") == "f_up");
  o.threshold.feature = "f_missing";
  CHECK_THROWS_WITH(pr::RulEstimator::fit(training_fleet(), o), Contains("feature 'f_missing' is missing"));
}

TEST_CASE("RulEstimator: Mahalanobis and GMM-NLL indicators", "[prognostics][estimator]") {
  for (const auto kind : {pr::IndicatorKind::mahalanobis, pr::IndicatorKind::gmm_nll}) {
    auto o = small_options();
    o.indicator = kind;
    o.model = pr::ModelKind::similarity;
    const auto est = pr::RulEstimator::fit(training_fleet(), o);
    const auto [score, coverage] = evaluate(est);
    INFO(pr::to_string(kind) << " score " << score << " coverage " << coverage);
    CHECK(score > 0.2);
    const auto back = pr::RulEstimator::from_json(nlohmann::json::parse(est.to_json().dump()));
    const auto unit = synthetic::exponential_unit("probe", 1.0 / 400.0, 5.0, 0.05, 9);
    CHECK(same(back.predict_all_times(unit, 0.9), est.predict_all_times(unit, 0.9)));
  }
}

TEST_CASE("RulEstimator: bad input names the unit, row or key", "[prognostics][estimator]") {
  const auto& est = fitted();
  auto unit = synthetic::exponential_unit("bad", 1.0 / 400.0, 5.0, 0.05, 3);
  auto nan = unit;
  nan.features(3, 1) = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_WITH(est.predict(nan, 0.9), Contains("unit 'bad' row 3") && Contains("non-finite"));
  auto backwards = unit;
  backwards.time[7] = backwards.time[6];
  CHECK_THROWS_WITH(est.predict(backwards, 0.9), Contains("unit 'bad' row 7"));
  CHECK_THROWS_WITH(est.predict(unit.prefix(1), 0.9), Contains("unit 'bad' has 1 row"));
  auto narrow = unit;
  narrow.features = unit.features.leftCols(2);
  CHECK_THROWS_WITH(est.predict(narrow, 0.9), Contains("unit 'bad' has 2 feature columns but 3"));
  CHECK_THROWS_WITH(est.predict(unit, 1.5), Contains("level"));
  auto training = training_fleet();
  training.units[2] = training.units[2].prefix(8);
  training.units[2].complete = true;
  CHECK_THROWS_WITH(pr::RulEstimator::fit(training, small_options()), Contains("unit '") && Contains("baseline needs"));
  auto doc = est.to_json();
  doc.erase("threshold");
  CHECK_THROWS_WITH(pr::RulEstimator::from_json(doc), Contains("missing key \"threshold\""));
  doc = est.to_json();
  doc["version"] = 2;
  CHECK_THROWS_WITH(pr::RulEstimator::from_json(doc), Contains("unsupported version 2"));
}

TEST_CASE("RulEstimator: an infinite bound in the selection report survives the JSON round trip",
          "[prognostics][estimator]") {
  auto doc = fitted().to_json();
  auto& first = doc.at("selection").at("models").at(0);
  first.at("lower").at(0) = "inf";  // a lower quantile that does not cross within the horizon
  first.at("upper").at(1) = "inf";
  const auto est = pr::RulEstimator::from_json(doc);
  CHECK(std::isinf(est.selection_report().models.front().lower.front()));
  const auto written = est.to_json();  // the writer must not turn +inf into null
  CHECK(written.at("selection").at("models").at(0).at("lower").at(0) == "inf");
  CHECK(written.at("selection").at("models").at(0).at("upper").at(1) == "inf");
  const auto again = pr::RulEstimator::from_json(nlohmann::json::parse(written.dump()));
  CHECK(again.to_json().dump() == written.dump());
  CHECK(std::isinf(again.selection_report().models.front().lower.front()));
}

TEST_CASE("RulEstimator: point_quantile moves the point RUL, not the interval; stored in the JSON",
          "[prognostics][estimator]") {
  auto o = small_options();
  o.model = pr::ModelKind::exponential;
  const auto median = pr::RulEstimator::fit(training_fleet(), o);
  o.point_quantile = 0.25;
  const auto low = pr::RulEstimator::fit(training_fleet(), o);
  const auto unit = synthetic::exponential_unit("probe", 1.0 / 380.0, 5.0, 0.05, 4242);
  const auto a = median.predict_all_times(unit, 0.9), b = low.predict_all_times(unit, 0.9);
  REQUIRE(a.size() == b.size());
  int lower_point = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    CHECK(a[i].lower == b[i].lower);
    CHECK(a[i].upper == b[i].upper);
    CHECK(b[i].rul <= a[i].rul);
    CHECK(b[i].rul >= b[i].lower);
    lower_point += b[i].rul < a[i].rul;
  }
  CHECK(lower_point > static_cast<int>(a.size()) / 2);
  const auto doc = low.to_json();
  CHECK(doc.at("options").at("point_quantile") == 0.25);
  CHECK(same(pr::RulEstimator::from_json(nlohmann::json::parse(doc.dump())).predict_all_times(unit, 0.9), b));
  auto old = doc;  // a document written before the option existed reports the median
  old.at("options").erase("point_quantile");
  CHECK(same(pr::RulEstimator::from_json(old).predict_all_times(unit, 0.9), a));
  o.point_quantile = 0;
  CHECK_THROWS_WITH(pr::RulEstimator::fit(training_fleet(), o), Contains("point_quantile"));
}

TEST_CASE("RulEstimator: onset switch — lifetime model while healthy, degradation model after a known onset",
          "[prognostics][estimator]") {
  const auto fleet = synthetic::onset_fleet(8, 0.05, 31);
  auto o = small_options();
  o.model = pr::ModelKind::exponential;
  o.onset_z = 8;
  const auto hybrid = pr::RulEstimator::fit(fleet, o);
  auto life_only = o;
  life_only.model = pr::ModelKind::weibull;
  life_only.onset_z = 0;
  const auto weibull = pr::RulEstimator::fit(fleet, life_only);
  const double onset = 320.0;  // not one of the training onsets
  const auto unit = synthetic::onset_unit("probe", onset, 100.0, 5.0, 0.05, 777);
  const auto p = hybrid.predict_all_times(unit, 0.9);
  const auto w = weibull.predict_all_times(unit, 0.9);
  std::size_t first_switch = p.size();
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p[i].status != pr::RulStatus::insufficient_data && p[i].model != "weibull") {
      first_switch = i;
      break;
    }
  REQUIRE(first_switch < p.size());
  // The switch comes after the true onset and within 80 time units (h reaches ~1 by then; noise 0.05).
  CHECK(p[first_switch].time > onset);
  CHECK(p[first_switch].time <= onset + 80);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (i < first_switch) {  // healthy: exactly the lifetime model's conditional survival at this age
      CHECK(p[i].model == "weibull");
      CHECK(p[i].rul == w[i].rul);
      CHECK(p[i].upper == w[i].upper);
    } else {  // latched: never back to the lifetime model
      CHECK(p[i].model == "exponential");
    }
  }
  // Stored in the document; reloading predicts identically; an older document (no key) has no switch.
  const auto doc = hybrid.to_json();
  CHECK(doc.at("options").at("onset_z") == 8.0);
  CHECK(same(pr::RulEstimator::from_json(nlohmann::json::parse(doc.dump())).predict_all_times(unit, 0.9), p));
  auto old = doc;
  old.at("options").erase("onset_z");
  const auto plain = pr::RulEstimator::from_json(old).predict_all_times(unit, 0.9);
  CHECK(plain.back().model == "exponential");
  CHECK(plain[first_switch / 2].model == "exponential");
  o.onset_z = -1;
  CHECK_THROWS_WITH(pr::RulEstimator::fit(fleet, o), Contains("onset_z"));
}
