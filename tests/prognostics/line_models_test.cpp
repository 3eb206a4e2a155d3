// The exponential and linear degradation models share one conjugate-line base (ConjugateLineModel):
// their predictions and documents are bit-identical to the values the separate classes produced before
// the base existed (recorded below with %.17g from commit a7cd378, same tracks, same seed).
#include <phm/prognostics.hpp>

#include <catch2/catch.hpp>

#include "synthetic.hpp"

#include <cstdio>
#include <string>
#include <type_traits>

namespace pr = phm::prognostics;

namespace {

std::vector<pr::DegradationTrack> tracks_of(const pr::Fleet& fleet) {
  std::vector<pr::DegradationTrack> out;
  for (const auto& u : fleet.units) out.push_back({u.time, u.features.col(0)});
  return out;
}

/// median, lower, upper, mean, point of the model after half the new unit, as %.17g text, and its document.
template <class Model>
std::string fingerprint() {
  const auto training = synthetic::exponential_fleet(6, 0.05, 17);
  const auto unit = synthetic::exponential_unit("new", 1.0 / 400.0, 5.0, 0.05, 1234);
  auto model = Model::fit(tracks_of(training), {});
  for (phm::Index i = 0; i < unit.rows() / 2; ++i) model.update(unit.time[i], unit.features(i, 0));
  pr::PredictSettings p;
  p.thresholds = {4.0, 5.0, 6.0};
  p.horizon = 2000;
  p.samples = 700;
  p.point_quantile = 0.3;
  const auto d = model.predict(p);
  char text[256];
  std::snprintf(text, sizeof text, "%.17g %.17g %.17g %.17g %.17g", d.median, d.lower, d.upper, d.mean, d.point);
  return std::string(text) + " " + model.to_json().dump();
}

}  // namespace

TEST_CASE("ConjugateLineModel: exponential and linear are bit-identical to the separate implementations",
          "[prognostics][line]") {
  static_assert(std::is_base_of_v<pr::ConjugateLineModel<pr::ExponentialDegradationModel>, pr::ExponentialDegradationModel>);
  static_assert(std::is_base_of_v<pr::ConjugateLineModel<pr::LinearDegradationModel>, pr::LinearDegradationModel>);
  const std::string exponential =
      R"golden(337.96558414787023 239.60683837908627 421.5370237219679 331.92969246729029 250.17908577167128 {"age")golden"
      R"golden(:320.0,"floor":4.079611387798768e-06,"line":{"noise_var":0.0007032772084897983,"prior_cov":[1.856882)golden"
      R"golden(8601875264e-05,-9.156912784418204e-05,0.07587247719544686],"prior_mean":[0.10550701383797782,1.85924)golden"
      R"golden(50754128942],"state":{"n":64.0,"sum_u":13.0,"sum_uu":3.4937500000000012,"sum_uy":7.874373851603691,")golden"
      R"golden(sum_y":30.998307062261823},"time_scale":800.0},"model":"exponential","phi":-0.12220576057830679})golden";
  const std::string linear =
      R"golden(493.88342598300034 295.19407123326255 709.06387239444143 494.6647776290406 332.31844638242524 {"age")golden"
      R"golden(:320.0,"line":{"noise_var":0.0550110077028908,"prior_cov":[2.2605758684781006e-05,-0.001984578369965)golden"
      R"golden(8807,0.49407470811063353],"prior_mean":[0.5663555492237246,4.699748772478063],"state":{"n":64.0,"sum)golden"
      R"golden(_u":13.0,"sum_uu":3.4937500000000012,"sum_uy":22.600860925689698,"sum_y":98.45178627090289},"time_sc)golden"
      R"golden(ale":800.0},"model":"linear"})golden";
  CHECK(fingerprint<pr::ExponentialDegradationModel>() == exponential);
  CHECK(fingerprint<pr::LinearDegradationModel>() == linear);
}
