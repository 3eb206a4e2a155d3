// The DegradationModel contract, run over every model: fit, online update, reset, predict, and a
// JSON save/restore mid-stream that continues exactly as the uninterrupted model.
#include <phm/prognostics.hpp>

#include <catch2/catch.hpp>

#include "synthetic.hpp"

#include <cmath>

namespace pr = phm::prognostics;

namespace {

std::vector<pr::DegradationTrack> tracks_of(const pr::Fleet& fleet) {
  std::vector<pr::DegradationTrack> out;
  for (const auto& u : fleet.units) out.push_back({u.time, u.features.col(0)});
  return out;
}

bool same(const pr::RulDistribution& a, const pr::RulDistribution& b) {
  return a.median == b.median && a.lower == b.lower && a.upper == b.upper && a.status == b.status &&
         a.mean == b.mean && a.probability_beyond_horizon == b.probability_beyond_horizon;
}

}  // namespace

TEMPLATE_TEST_CASE("DegradationModel contract", "[prognostics][contract]", pr::ExponentialDegradationModel,
                   pr::LinearDegradationModel, pr::ParticleFilterModel, pr::SimilarityModel, pr::WeibullModel) {
  static_assert(pr::DegradationModel<TestType>);
  const auto training = synthetic::exponential_fleet(6, 0.05, 17);
  const auto unit = synthetic::exponential_unit("new", 1.0 / 400.0, 5.0, 0.05, 1234);
  auto model = TestType::fit(tracks_of(training), {});
  pr::PredictSettings p;
  p.thresholds = {5.0};
  p.horizon = 2000;
  p.samples = 500;
  const phm::Index half = unit.rows() / 2;
  for (phm::Index i = 0; i < half; ++i) model.update(unit.time[i], unit.features(i, 0));
  CHECK(model.age() == unit.time[half - 1]);
  const auto at_half = model.predict(p);
  CHECK(std::isfinite(at_half.median));
  CHECK(at_half.lower <= at_half.median);
  CHECK(at_half.median <= at_half.upper);
  // Save mid-stream, restore, and continue both: identical predictions.
  auto restored = TestType::from_json(nlohmann::json::parse(model.to_json().dump()));
  CHECK(same(restored.predict(p), at_half));
  for (phm::Index i = half; i < unit.rows(); ++i) {
    model.update(unit.time[i], unit.features(i, 0));
    restored.update(unit.time[i], unit.features(i, 0));
  }
  CHECK(same(restored.predict(p), model.predict(p)));
  // Same seed, same numbers; reset returns to the prior.
  CHECK(same(model.predict(p), model.predict(p)));
  model.reset();
  for (phm::Index i = 0; i < half; ++i) model.update(unit.time[i], unit.features(i, 0));
  CHECK(same(model.predict(p), at_half));
  // True remaining life at the half: life − t_half; the models trained on similar units get the right order.
  const double truth = std::log(5.0) * 400.0 - unit.time[half - 1];
  CHECK(at_half.median > 0.3 * truth);
  CHECK(at_half.median < 3.0 * truth);
}
