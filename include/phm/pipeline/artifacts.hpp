// The tables and model files of a report, built from pipeline::Results (docs/reproduce.md,
// "Report folder"). `phm reproduce` formats them (CSV, JSON, Markdown) and writes them; a user
// can build the same tables for their own analysis without the tool.
#ifndef PHM_PIPELINE_ARTIFACTS_HPP
#define PHM_PIPELINE_ARTIFACTS_HPP

#include <phm/io.hpp>
#include <phm/pipeline/run.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace phm::pipeline {

/// Sampling rate of the signals [Hz] (the simulation's or the user's input).
[[nodiscard]] double sample_rate(const Results& results);
/// Time between consecutive window starts [s].
[[nodiscard]] double window_hop_seconds(const Results& results);

/// signals.csv: mode, t, alpha of every kept sample.
[[nodiscard]] io::Table signals_table(const Results& results);
/// features.csv: mode, t_start, the features, then hi_<tag> and rul_<tag> of every indicator.
[[nodiscard]] io::Table features_table(const Results& results);
/// mode_table.csv: per mode the windows, median HI and Normalized-RUL of every indicator, the
/// Mahalanobis exceedance, the median LSTM target and predictions (NaN without the LSTM).
[[nodiscard]] io::Table mode_table(const Results& results);
/// bic.csv: the BIC/AIC/mean log-likelihood of every candidate mixture (NaN where it failed).
[[nodiscard]] io::Table bic_table(const Results& results);
/// predictions.csv: per sequence mode, t_start, split, target, prediction. Empty without the LSTM.
[[nodiscard]] io::Table predictions_table(const Results& results);
/// training_history.csv: epoch, train/validation loss, gradient norm. Empty without the LSTM.
[[nodiscard]] io::Table history_table(const Results& results);
/// timings.json: wall time of every stage and the headline numbers.
[[nodiscard]] nlohmann::json timings_json(const Results& results);

/// A fitted model as the document written to the report folder.
struct ModelFile {
  std::string name;         ///< file name in the report folder
  nlohmann::json document;  ///< reloadable: health::indicator_from_json / lstm::model_from_json
};

/**
 * @brief Every fitted model of `results`: `<tag>_indicator.json` per indicator (the indicator's
 *        to_json() plus "columns", the feature names, so that `phm gmm score` picks them from a
 *        features CSV) and `lstm_weights.json` (PyTorch state_dict names) when the LSTM was trained.
 */
[[nodiscard]] std::vector<ModelFile> model_files(const Results& results);

/// The trained LSTM's predictions on `sequences` (either precision). @throws when not trained.
[[nodiscard]] Vector predict(const TrainedLstm& model, const lstm::SequenceSet& sequences);

}  // namespace phm::pipeline

#endif  // PHM_PIPELINE_ARTIFACTS_HPP
