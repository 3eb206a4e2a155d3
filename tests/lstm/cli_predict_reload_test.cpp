// `phm lstm predict` applies the standardizer stored by `phm lstm train --standardize`: its output
// equals the library's prediction on features z-scored here by hand from the file's mean_ and
// scale_. Fixtures: tests/data/lstm/cli_standardize/ (make_cli_standardize.py);
// tests/cli/reloaded_fixtures.cmake checks that today's tool still writes them byte for byte.
#include <phm/io.hpp>
#include <phm/lstm.hpp>

#include <catch2/catch.hpp>

#include <string>
#include <vector>

TEST_CASE("lstm predict: the CLI's predictions are the model's on features standardized by hand",
          "[lstm][unit][cli]") {
  const std::string dir = std::string(PHM_TEST_DATA_DIR) + "/lstm/cli_standardize/";
  const nlohmann::json doc = phm::io::read_json(dir + "weights.json");
  const auto mean = doc.at("standardizer").at("mean_").get<std::vector<double>>();
  const auto scale = doc.at("standardizer").at("scale_").get<std::vector<double>>();
  REQUIRE(mean.size() == 2);
  REQUIRE(scale.size() == 2);
  const auto model = phm::lstm::model_from_json<double>(doc);
  const auto data = phm::lstm::read_sequence_csv(dir + "seq.csv", true);
  REQUIRE(data.features == doc.at("features").get<std::vector<std::string>>());
  phm::lstm::SequenceSet raw(2), standardized(2);
  for (phm::Index n = 0; n < data.set.size(); ++n) {
    phm::Matrix z = data.set.frames(n);
    for (phm::Index t = 0; t < z.rows(); ++t)
      for (phm::Index j = 0; j < z.cols(); ++j)
        z(t, j) = (z(t, j) - mean[static_cast<std::size_t>(j)]) / scale[static_cast<std::size_t>(j)];
    standardized.add(z, data.set.target(n), data.set.group(n));
    raw.add(data.set.frames(n), data.set.target(n), data.set.group(n));
  }
  const phm::Vector expected = model.predict(standardized);
  const phm::Vector cli = phm::io::read_csv(dir + "pred.csv").column("predicted");
  REQUIRE(cli.size() == 8);
  REQUIRE(expected.size() == 8);
  for (phm::Index n = 0; n < 8; ++n) CHECK(cli[n] == expected[n]);  // bit for bit: same arithmetic, round-trip CSV
  // Without the standardizer (f1 ~ 100 saturates the gates) the predictions differ.
  CHECK((model.predict(raw) - cli).cwiseAbs().maxCoeff() > 1e-3);
}
