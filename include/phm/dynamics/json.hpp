// JSON for the dynamics module (nlohmann::json). Readers reject unknown keys and bad
// values with a message naming the key, e.g. "drivetrain.motor_inertia: must be positive,
// got -1"; missing keys take the documented defaults. The pipeline configuration embeds
// these objects under "drivetrain", "modes" and "scenario".
#ifndef PHM_DYNAMICS_JSON_HPP
#define PHM_DYNAMICS_JSON_HPP

#include <phm/dynamics/modes.hpp>
#include <phm/dynamics/scenario.hpp>

#include <nlohmann/json.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace phm::dynamics {

/// A time table as JSON rows [[x, y], ...], the form of every table in the dynamics files.
[[nodiscard]] nlohmann::json time_table_to_json(const TimeTable& table);
/// @throws phm::invalid_argument "<where>: must be an array of [x, y] pairs, got ..." or
/// "<where>[i]: must be a pair of numbers [x, y], got ..."; values are checked by validate().
[[nodiscard]] TimeTable time_table_from_json(const nlohmann::json& rows, const std::string& where);

/// @throws phm::invalid_argument for a user callable (drive or disturbance kind custom).
[[nodiscard]] nlohmann::json drivetrain_to_json(const Drivetrain& drivetrain);
[[nodiscard]] Drivetrain drivetrain_from_json(const nlohmann::json& j, std::string_view path = "drivetrain");

[[nodiscard]] nlohmann::json mode_to_json(const Mode& mode);
[[nodiscard]] Mode mode_from_json(const nlohmann::json& j, std::string_view path = "mode");

/// A JSON array of modes.
[[nodiscard]] nlohmann::json modes_to_json(const std::vector<Mode>& modes);
/// A stand-alone mode file: {"format": "phm.modes", "version": 1, "modes": [...]}.
[[nodiscard]] nlohmann::json modes_document(const std::vector<Mode>& modes);
/// Accepts an array of modes or a "phm.modes" document; names must be unique.
[[nodiscard]] std::vector<Mode> modes_from_json(const nlohmann::json& j, std::string_view path = "modes");

[[nodiscard]] nlohmann::json scenario_to_json(const ScenarioOptions& options);
[[nodiscard]] ScenarioOptions scenario_from_json(const nlohmann::json& j, std::string_view path = "scenario");

/// Everything `phm simulate` and `phm reproduce` need from a configuration.
struct Config {
  Drivetrain drivetrain{};
  std::vector<Mode> modes = paper_modes();
  ScenarioOptions scenario{};
};
/// Reads the keys "drivetrain", "modes" and "scenario" of `doc` when present (other keys of a
/// larger pipeline configuration are left to their owners).
[[nodiscard]] Config config_from_json(const nlohmann::json& doc);
[[nodiscard]] nlohmann::json config_to_json(const Config& config);

}  // namespace phm::dynamics

#endif  // PHM_DYNAMICS_JSON_HPP
