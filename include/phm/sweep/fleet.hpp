// phm::sweep fleet scoring — one fitted health indicator mapped over many units' feature files,
// one row per unit, on the same executors, checkpoints and resume as a parameter sweep
// (docs/sweep.md, "Fleet scoring").
#ifndef PHM_SWEEP_FLEET_HPP
#define PHM_SWEEP_FLEET_HPP

#include <phm/health.hpp>
#include <phm/sweep/run.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace phm::sweep {

/// A fitted indicator and the units it scores.
struct FleetScoring {
  nlohmann::json model_document;                          ///< as read (health::indicator_from_json + "columns")
  std::shared_ptr<const health::HealthIndicator> model;
  std::vector<std::string> columns;                       ///< feature columns every unit file must hold
  std::vector<std::filesystem::path> units;               ///< one feature table (CSV, .npy, ...) per unit
  std::optional<health::HealthReference> reference;       ///< HI_H and HI_F for the Normalized-RUL (Eq. 5)
};

/**
 * @brief Prepare fleet scoring. `model_document` is an indicator file as `phm reproduce` or
 *        `phm gmm fit` write it; its "columns" name the features (required). `hi_h`/`hi_f`, when
 *        given (both), add the Normalized-RUL of Eq. (5) per unit.
 * @throws phm::invalid_argument on a model the indicator registry refuses, no "columns", no units,
 *         a unit given twice, or HI_F <= HI_H.
 */
[[nodiscard]] FleetScoring fleet_scoring(const nlohmann::json& model_document, std::vector<std::filesystem::path> units,
                                         std::optional<double> hi_h = {}, std::optional<double> hi_f = {});

/// Result columns of a unit: windows, the HI's median, mean, max and last value, then (with a
/// reference) the Normalized-RUL of the median HI and the fraction of windows beyond HI_F.
[[nodiscard]] std::vector<std::string> fleet_columns(const FleetScoring& fleet);
/// Score unit `index` (never throws: an unreadable file or a missing column fails the unit).
[[nodiscard]] PointRecord score_unit(const FleetScoring& fleet, std::size_t index);
/// The document that identifies the scoring (DIR/design.json): model, units, reference.
[[nodiscard]] nlohmann::json fleet_to_json(const FleetScoring& fleet);

/// Every unit not yet in `dir`, then DIR/results.csv (columns "unit", "file", fleet_columns()).
template <Executor E>
SweepSummary score_fleet(const FleetScoring& fleet, const std::filesystem::path& dir, E& executor,
                         const SweepOptions& options = {}) {
  ResultsLayout layout;
  layout.parameters = {"unit", "file"};
  layout.columns = fleet_columns(fleet);
  for (const auto& u : fleet.units) layout.values.push_back({u.stem().string(), u.string()});
  return run_records(dir, fleet_to_json(fleet), layout, [&fleet](std::size_t i) { return score_unit(fleet, i); },
                     executor, options);
}

}  // namespace phm::sweep

#endif  // PHM_SWEEP_FLEET_HPP
