// phm::pipeline::run — the paper end to end: §3 simulation → §4 features, PCA, Mahalanobis →
// §5 GMM-NLL health indicator and Normalized-RUL → §6 CWT–LSTM (docs/reproduce.md).
//
// One Config holds every parameter of every stage (JSON format "phm.pipeline"); run()
// executes the stages and returns every intermediate result, so that a report, a plot or a
// user's own analysis can be built on top without recomputing anything. Nothing here prints
// or writes files: the `phm reproduce` tool does that with the Results.
#ifndef PHM_PIPELINE_RUN_HPP
#define PHM_PIPELINE_RUN_HPP

#include <phm/core.hpp>
#include <phm/cwt.hpp>
#include <phm/dynamics.hpp>
#include <phm/features.hpp>
#include <phm/gmm.hpp>
#include <phm/health.hpp>
#include <phm/lstm.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string_view>
#include <variant>
#include <string>
#include <vector>

namespace phm::pipeline {

/// A recorded signal of the user's instead of the simulator: one CSV, one row per sample, a
/// label column cutting it into segments (each run of equal labels is one "mode", in order of
/// first appearance), and the labels that count as healthy training data.
struct SignalInput {
  std::string csv;                           ///< path of the CSV file
  std::string column = "alpha";              ///< the signal column
  std::string label_column = "mode";         ///< segment labels (text or numbers)
  std::vector<std::string> healthy_labels;   ///< labels of the healthy segments (required)
  double sample_rate = 1000;                 ///< fs [Hz]
  double skip_seconds = 0;                   ///< dropped at the start of every segment [s]
};

/// §4 settings.
struct FeatureStage {
  features::WindowOptions windows{};         ///< 100 samples, hop 100 (docs/reference_scenario.md)
  bool extended = false;                     ///< add the extended feature set
  double mahalanobis_level = 0.95;           ///< χ²(d) threshold level, 95 % (docs/reference_scenario.md)
  double holdout_fraction = 0.3;             ///< last part of every healthy mode held out for the false-alarm rate (our choice)
};

/// §5 settings.
struct HealthStage {
  gmm::SelectOptions gmm = default_gmm();    ///< BIC over K = 1..8, full, 5 restarts, reg 1e-6, seed 42
  double k_sigma = 7;                        ///< HI_F = HI_H + k σ_H (Eq. 6)

  [[nodiscard]] static gmm::SelectOptions default_gmm();
};

/// §6 settings.
struct PrognosticsStage {
  double fmin = 2, fmax = 400, voices = 8;   ///< scale grid [Hz] (docs/reference_scenario.md)
  cwt::CwtOptions cwt{};                     ///< analytic Morlet ω0 = 6, L1 (docs/reference_scenario.md); sampling_rate is set from the data
  bool multirate = true;                     ///< fast pooled frames (error bound in docs/cwt.md)
  lstm::SequenceOptions sequences{};         ///< 10 frames, stride 1, median target
  lstm::SplitOptions split{};                ///< 70 % / 15 % of it validation / 30 % test, per mode, in time
  lstm::ModelConfig model = default_model(); ///< 1 layer, 32 hidden, sigmoid
  lstm::TrainOptions train{};                ///< Adam lr 1e-3, batch 32, ≤ 60 epochs, patience 10, clip 1.0, seed 42
  std::uint64_t model_seed = default_seed;   ///< initialisation of the weights
  bool single_precision = true;              ///< train in float (as PyTorch does); false = double

  [[nodiscard]] static lstm::ModelConfig default_model();
};

/// Every parameter of the pipeline. Defaults are the reference scenario of docs/reference_scenario.md ("paper" preset).
struct Config {
  dynamics::Config simulation{};             ///< drivetrain, modes M0–M9, scenario (20 s, 1 kHz, noise 1, seed 42)
  std::optional<SignalInput> input;          ///< when set, replaces the simulation
  FeatureStage features{};
  HealthStage health{};
  PrognosticsStage prognostics{};
  bool run_lstm = true;                      ///< false stops after §5 (and the CWT frames)
  unsigned threads = 0;                      ///< 0 = hardware concurrency; results do not depend on it
};

/// The reference configuration (docs/reference_scenario.md).
[[nodiscard]] Config paper_config();
/// Parse a "phm.pipeline" document. Every key is optional (defaults as paper_config()); unknown keys
/// and bad values are rejected with a message naming the key, e.g. "lstm.batch: must be >= 1, got 0".
[[nodiscard]] Config config_from_json(const nlohmann::json& doc);
/// The full document (every key), readable by config_from_json.
[[nodiscard]] nlohmann::json config_to_json(const Config& config);

/// One health indicator on one mode: per-window HI and Normalized-RUL, and the mode's medians.
struct IndicatorTrack {
  Vector hi;                                 ///< HI per window (Eq. 3 for GMM-NLL, D² for Mahalanobis)
  Vector rul;                                ///< per-window Normalized-RUL (Eq. 5)
  double median_hi = 0;                      ///< Eq. 4
  double mode_rul = 0;                       ///< Eq. 5 of the mode median
};

/// One mode (a simulated mode or a segment of the user's signal) through every stage.
struct ModeResult {
  std::string name;
  bool healthy = false;
  Vector t;                                  ///< [s] kept samples
  Vector alpha;                              ///< measured signal (after the transient)
  std::optional<dynamics::IntegrationStats> integration;  ///< when simulated
  features::FeatureMatrix features;          ///< §4 (raw, not standardised)
  Matrix pca_scores;                         ///< windows × 2: first two principal components (standardised features)
  std::vector<IndicatorTrack> indicators;    ///< one per Results::indicators, same order
  double mahalanobis_exceedance = 0;         ///< fraction of windows with D² above the χ² threshold
  Matrix frames;                             ///< §6 CWT frames, windows × scales
  Vector sequence_start;                     ///< first window of every sequence
  Vector sequence_target, sequence_prediction;  ///< Normalized-RUL target and LSTM prediction per sequence
  std::vector<int> sequence_split;           ///< 0 train, 1 validation, 2 test
  double median_prediction = 0;              ///< over all of the mode's sequences
  double median_test_prediction = 0;         ///< over the mode's test sequences
};

/// A health indicator fitted on the healthy windows, held through the HealthIndicator interface,
/// with its references (Eq. 6) and quality metrics.
struct FittedIndicator {
  std::shared_ptr<const health::HealthIndicator> model;  ///< raw features in, HI out; to_json() reloads with health::indicator_from_json
  std::string tag;                           ///< short name in file and column names: "gmm", "mahalanobis"
  std::string label;                         ///< for tables and figures: "GMM-NLL", "Mahalanobis D^2"
  health::HealthReference reference;
  health::QualityMetrics quality;
};

/// The LSTM as trained: float (the default, as PyTorch) or double; empty when not trained.
using TrainedLstm = std::variant<std::monostate, lstm::Model<float>, lstm::Model<double>>;

/// Wall time of every stage [s].
struct StageTimes {
  double simulate = 0, features = 0, gmm_health = 0, cwt = 0, lstm = 0, total = 0;
};

struct Results {
  Config config;
  std::vector<ModeResult> modes;
  std::vector<std::string> feature_names;
  features::Standardizer scaler;             ///< fitted on the healthy windows
  features::Pca pca;                         ///< fitted on the standardised healthy windows
  features::MahalanobisModel mahalanobis;    ///< one Gaussian on the standardised healthy windows
  double mahalanobis_threshold = 0;          ///< χ²(d) at the configured level
  double mahalanobis_false_alarm = 0;        ///< on held-out healthy windows, model fitted on the rest
  double mahalanobis_false_alarm_in_sample = 0;  ///< on all healthy windows, model fitted on all of them
  features::MahalanobisModel pca_gaussian;   ///< one Gaussian on the healthy PCA scores (the 2-D ellipse of Fig. 5)
  gmm::SelectionResult selection;            ///< BIC curve and the chosen mixture
  gmm::GaussianMixture gmm;                  ///< the chosen mixture (on standardised features)
  /// [primary] GMM-NLL (its Normalized-RUL is the LSTM's target), then the Mahalanobis baseline.
  std::vector<FittedIndicator> indicators;
  static constexpr std::size_t primary = 0;
  Vector frequencies;                        ///< CWT frame frequencies [Hz]
  bool lstm_trained = false;
  lstm::TrainResult training;
  std::vector<lstm::EpochReport> history;
  TrainedLstm lstm;                          ///< the trained model (phm::lstm::to_json gives PyTorch state_dict names)
  double test_rmse = 0, test_mae = 0;
  Index train_sequences = 0, validation_sequences = 0, test_sequences = 0;
  StageTimes times;

  /// Position of the indicator whose HealthIndicator::name() or tag is `name`.
  /// @throws phm::invalid_argument when there is none.
  [[nodiscard]] std::size_t indicator_index(std::string_view name) const;
  /// Indicator `name` (see indicator_index) and its track on mode `m`.
  [[nodiscard]] const FittedIndicator& indicator(std::string_view name) const { return indicators[indicator_index(name)]; }
  [[nodiscard]] const IndicatorTrack& track(const ModeResult& m, std::string_view name) const {
    return m.indicators[indicator_index(name)];
  }
};

/**
 * @brief Run every stage of the paper on `config`.
 * `progress(stage, done, total)` reports each stage ("simulate", "features", "gmm", "cwt",
 * "lstm" with one call per epoch) from the calling thread.
 * @throws phm::invalid_argument on an invalid configuration or input signal.
 */
[[nodiscard]] Results run(const Config& config, const ProgressCallback& progress = {});

}  // namespace phm::pipeline

#endif  // PHM_PIPELINE_RUN_HPP
