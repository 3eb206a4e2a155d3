// Integration: the reduced reference scenario through every stage of the paper.
#include <phm/io.hpp>
#include <phm/pipeline.hpp>

#include <catch2/catch.hpp>

#include <algorithm>
#include <string>

namespace {

const phm::pipeline::Config& small_config() {
  static const auto config =
      phm::pipeline::config_from_json(phm::io::read_json(std::string(PHM_TEST_DATA_DIR) + "/pipeline/small.json"));
  return config;
}

const phm::pipeline::Results& small_results() {
  static const auto results = phm::pipeline::run(small_config());
  return results;
}

/// The GMM-NLL track of a mode (the primary indicator, whose Normalized-RUL the LSTM learns).
const phm::pipeline::IndicatorTrack& gmm(const phm::pipeline::ModeResult& m) {
  return m.indicators[phm::pipeline::Results::primary];
}

}  // namespace

TEST_CASE("run: every stage runs on the reduced scenario and keeps the paper's invariants", "[pipeline][integration]") {
  const auto& r = small_results();
  REQUIRE(r.modes.size() == 6);
  double healthy_max = -1e300;
  for (const auto& m : r.modes) {
    // 5 s kept at 1 kHz in windows of 100 samples.
    REQUIRE(m.features.rows() == 50);
    REQUIRE(gmm(m).hi.size() == 50);
    REQUIRE(m.frames.rows() == 50);
    REQUIRE(m.frames.cols() == r.frequencies.size());
    REQUIRE(gmm(m).rul.minCoeff() >= 0.0);
    REQUIRE(gmm(m).rul.maxCoeff() <= 1.0);
    REQUIRE(gmm(m).mode_rul >= 0.0);
    REQUIRE(gmm(m).mode_rul <= 1.0);
    REQUIRE(m.sequence_prediction.size() == m.sequence_target.size());
    REQUIRE(m.sequence_prediction.minCoeff() >= 0.0);  // sigmoid output
    REQUIRE(m.sequence_prediction.maxCoeff() <= 1.0);
    if (m.healthy) healthy_max = std::max(healthy_max, gmm(m).median_hi);
  }
  // The severe modes (exponentially growing disturbance on a worn bearing) score above every
  // healthy mode, and the most severe one is the least healthy (Fig. 6-7 of the paper).
  REQUIRE(gmm(r.modes[4]).median_hi > healthy_max);
  REQUIRE(gmm(r.modes[5]).median_hi > healthy_max);
  REQUIRE(gmm(r.modes[5]).mode_rul <= gmm(r.modes[3]).mode_rul);
  // Eq. (6): HI_F = HI_H + 7 sigma_H.
  const auto& reference = r.indicator("gmm").reference;
  REQUIRE(reference.hi_f == Approx(reference.hi_h + 7 * reference.sigma_h).epsilon(1e-12));
  // Healthy windows sit at Normalized-RUL ~ 1 by construction: their median is HI_H.
  REQUIRE(gmm(r.modes[0]).mode_rul > 0.9);
  REQUIRE(r.lstm_trained);
  REQUIRE(r.test_sequences > 0);
  REQUIRE(r.test_rmse >= r.test_mae);  // RMSE >= MAE always
  REQUIRE(r.selection.candidates.size() == 4);
}

// Thread-count independence of every table (LSTM on, 1/2/4 threads) and a pinned numeric
// snapshot: snapshot_test.cpp.

TEST_CASE("config_from_json: round trip and clear errors", "[pipeline][unit]") {
  const auto doc = phm::pipeline::config_to_json(small_config());
  const auto back = phm::pipeline::config_from_json(doc);
  REQUIRE(phm::pipeline::config_to_json(back) == doc);
  REQUIRE(back.prognostics.model.hidden_size == 8);
  REQUIRE(back.simulation.modes.size() == 6);

  auto bad = doc;
  bad["lstm"]["bacth"] = 3;
  REQUIRE_THROWS_WITH(phm::pipeline::config_from_json(bad), Catch::Contains("lstm.bacth: unknown key"));
  bad = doc;
  bad["lstm"]["batch"] = 0;
  REQUIRE_THROWS_WITH(phm::pipeline::config_from_json(bad), Catch::Contains("lstm.batch: must be >= 1, got 0"));
  bad = doc;
  bad["gmm"]["k_max"] = 0;
  REQUIRE_THROWS_WITH(phm::pipeline::config_from_json(bad), Catch::Contains("gmm.k_max"));
  bad = doc;
  bad["surprise"] = true;
  REQUIRE_THROWS_WITH(phm::pipeline::config_from_json(bad), Catch::Contains("surprise: unknown key"));
  bad = doc;
  bad["format"] = "phm.gmm";
  REQUIRE_THROWS_AS(phm::pipeline::config_from_json(bad), phm::invalid_argument);
  bad = doc;
  bad["cwt"]["fmax"] = 1.0;
  REQUIRE_THROWS_WITH(phm::pipeline::config_from_json(bad), Catch::Contains("cwt.fmax: must exceed fmin"));
}

TEST_CASE("run: a user's recorded signal with labelled segments replaces the simulator", "[pipeline][integration]") {
  // Segments "ok" (healthy) and "worn", built from the simulator so the test is self-contained.
  const auto& r = small_results();
  phm::io::Table t;
  std::vector<std::string> label;
  phm::Vector alpha(r.modes[0].alpha.size() + r.modes[1].alpha.size() + r.modes[5].alpha.size());
  alpha << r.modes[0].alpha, r.modes[1].alpha, r.modes[5].alpha;
  label.insert(label.end(), static_cast<std::size_t>(r.modes[0].alpha.size() + r.modes[1].alpha.size()), "ok");
  label.insert(label.end(), static_cast<std::size_t>(r.modes[5].alpha.size()), "worn");
  t.add_column("accel", alpha);
  t.add_column("state", label);
  const auto path = std::filesystem::temp_directory_path() / "phm_pipeline_user_signal.csv";
  phm::io::write_csv(path, t);

  auto config = small_config();
  config.input = phm::pipeline::SignalInput{path.string(), "accel", "state", {"ok"}, 1000.0, 0.5};
  config.run_lstm = false;
  const auto u = phm::pipeline::run(config);
  REQUIRE(u.modes.size() == 2);
  REQUIRE(u.modes[0].name == "ok");
  REQUIRE(u.modes[0].healthy);
  REQUIRE_FALSE(u.modes[1].healthy);
  REQUIRE(u.modes[0].alpha.size() == 10000 - 500);  // skip_seconds dropped at the segment start
  REQUIRE(gmm(u.modes[1]).median_hi > gmm(u.modes[0]).median_hi);

  config.input->healthy_labels = {"new"};
  REQUIRE_THROWS_WITH(phm::pipeline::run(config), Catch::Contains("label 'new' does not occur"));
  config.input->column = "alpha";
  REQUIRE_THROWS_WITH(phm::pipeline::run(config), Catch::Contains("no column named 'alpha'"));
  std::filesystem::remove(path);
}

TEST_CASE("model files: every file the report writes reloads and scores the same numbers", "[pipeline][integration]") {
  const auto& r = small_results();
  const auto files = phm::pipeline::model_files(r);
  std::vector<std::string> names;
  for (const auto& f : files) names.push_back(f.name);
  REQUIRE(names == std::vector<std::string>{"gmm_indicator.json", "mahalanobis_indicator.json", "lstm_weights.json"});
  // Through text, as the report folder holds them. Tolerance: the mixture is rebuilt from its
  // covariances (Cholesky factors recomputed), which may move the last bits of −log p.
  for (std::size_t i = 0; i < r.indicators.size(); ++i) {
    const auto doc = nlohmann::json::parse(files[i].document.dump(2));
    REQUIRE(doc["columns"].get<std::vector<std::string>>() == r.feature_names);
    const auto reloaded = phm::health::indicator_from_json(doc);
    REQUIRE(reloaded->name() == r.indicators[i].model->name());
    for (const auto& m : r.modes) {
      const phm::Vector hi = reloaded->evaluate(m.features.values);
      const phm::Vector& expected = m.indicators[i].hi;
      REQUIRE(hi.size() == expected.size());
      REQUIRE((hi - expected).cwiseAbs().maxCoeff() <= 1e-10 * (1.0 + expected.cwiseAbs().maxCoeff()));
    }
  }
  // The LSTM (float, as trained): the same predictions on every mode's sequences, up to float
  // rounding (the run predicted all modes in one batch, here each mode is its own batch).
  const auto weights = nlohmann::json::parse(files[2].document.dump(2));
  const auto model = phm::lstm::model_from_json<float>(weights);
  const auto& config = small_config().prognostics;
  for (std::size_t k = 0; k < r.modes.size(); ++k) {
    const auto& m = r.modes[k];
    const auto seqs = phm::lstm::make_sequences(m.frames, m.indicators[phm::pipeline::Results::primary].rul.head(m.frames.rows()),
                                                config.sequences, static_cast<int>(k));
    REQUIRE((model.predict(seqs) - m.sequence_prediction).cwiseAbs().maxCoeff() <= 1e-6);
  }
}
