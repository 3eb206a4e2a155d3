// `phm gmm fit --standardize` writes a model that the library reloads and scores to the numbers
// `phm gmm score` printed, and those numbers are the NLL SciPy computes from the file's own fields
// (z-scoring by the stored standardizer included). Fixtures: tests/data/health/gmm_standardize/,
// written by make_gmm_standardize.py; tests/cli/reloaded_fixtures.cmake checks that today's tool
// still writes them byte for byte.
#include <phm/health.hpp>
#include <phm/io.hpp>

#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "support/tolerance.hpp"

using phm::test::IsClose;

TEST_CASE("indicator_from_json: a `phm gmm fit --standardize` model scores as `phm gmm score` and as SciPy",
          "[health][unit][reference]") {
  const std::string dir = std::string(PHM_TEST_DATA_DIR) + "/health/gmm_standardize/";
  const nlohmann::json doc = phm::io::read_json(dir + "model.json");
  REQUIRE(doc.at("standardizer").is_object());  // the fixture is a standardized model
  const auto indicator = phm::health::indicator_from_json(doc);
  REQUIRE(indicator->standardizer().has_value());
  const phm::io::Table features = phm::io::read_csv(dir + "feat.csv");
  const phm::Vector nll = indicator->evaluate(features.matrix({"rms", "peak", "kurt"}));
  const phm::Vector cli = phm::io::read_csv(dir + "score.csv").column("nll");
  const auto scipy = phm::io::read_json(dir + "nll_scipy.json").at("nll").get<std::vector<double>>();
  REQUIRE(nll.size() == 60);
  REQUIRE(cli.size() == 60);
  REQUIRE(scipy.size() == 60);
  for (phm::Index i = 0; i < nll.size(); ++i) {
    INFO("row " << i);
    CHECK(nll[i] == cli[i]);  // bit for bit: the CLI writes doubles in round-trip form
    // measured 1.0e-15 relative (2.7e-15 absolute on values 3..12)
    CHECK_THAT(nll[i], IsClose(scipy[static_cast<std::size_t>(i)], {.abs = 0, .rel = 1e-13}));
  }
  // The standardizer matters: the same mixture on the raw features gives other numbers.
  const auto raw_doc = [&] {
    nlohmann::json d = doc;
    d.erase("standardizer");
    return d;
  }();
  const phm::Vector unscaled = phm::health::indicator_from_json(raw_doc)->evaluate(features.matrix({"rms", "peak", "kurt"}));
  CHECK((unscaled - nll).cwiseAbs().maxCoeff() > 1.0);
}
