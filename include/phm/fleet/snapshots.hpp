// phm::fleet — folders of snapshot files, one unit per folder, one file per snapshot
// (the FEMTO / PRONOSTIA layout of the IEEE PHM 2012 challenge), turned into one row of
// features per snapshot. See docs/fleet.md.
#ifndef PHM_FLEET_SNAPSHOTS_HPP
#define PHM_FLEET_SNAPSHOTS_HPP

#include <phm/core.hpp>
#include <phm/prognostics/fleet.hpp>

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace phm::fleet {

/**
 * @brief How a snapshot folder is read.
 *
 * Every file of a folder whose name matches `pattern` is one snapshot; files are ordered
 * naturally (digit runs compare by value: acc_2 < acc_10) and snapshot k (0-based) is given the
 * time k × interval, because the clocks written inside the files cannot be trusted (FEMTO files
 * skip and restart). Fields are separated by `,` `;` tab or spaces (detected from the first line);
 * a first line with a non-numeric field is a header.
 */
struct SnapshotOptions {
  std::string pattern = "acc_*.csv";  ///< file-name glob: `*` any run, `?` one character
  /// Channels: each a 1-based column index ("5") or, when the files have a header, a column name.
  std::vector<std::string> columns = {"5", "6"};
  double sampling_rate = 25600.0;  ///< fs [Hz] of the samples inside a snapshot (FEMTO: 25.6 kHz)
  double interval = 10.0;          ///< time between snapshots, in the time unit of the result (FEMTO: 10 s)
  unsigned threads = 0;            ///< worker threads; 0 = hardware concurrency. The result does not depend on it.
  ProgressCallback progress{};     ///< ("snapshots", done, total), called from worker threads under a lock
};

/// Names of the features computed per channel, in column order (without the channel prefix).
[[nodiscard]] const std::vector<std::string>& snapshot_feature_names();

/**
 * @brief Features of one snapshot channel x_1..x_L: the phm::features time-domain set with the
 * shape statistics (features/time_domain.hpp: mean, rms, std, var, peak_to_peak, max, min,
 * crest_factor, skewness, kurtosis, shape/impulse/clearance factors) and `peak` = max |x_i|
 * (the quantity of a physical limit such as FEMTO's 20 g). Spectral features are left out:
 * their direct DFT costs O(L²) per snapshot, too slow for 24,000 snapshots of 2,560 samples.
 */
[[nodiscard]] Vector snapshot_features(const Eigen::Ref<const Vector>& samples);

/// Column prefix of a channel: "c5" for index "5", the name itself otherwise.
[[nodiscard]] std::string channel_prefix(std::string_view column);

/// Glob match of a file name: `*` matches any run (also empty), `?` one character.
[[nodiscard]] bool glob_match(std::string_view pattern, std::string_view name) noexcept;
/// Natural order: runs of digits compare by numeric value, the rest character by character.
[[nodiscard]] bool natural_less(std::string_view a, std::string_view b) noexcept;

/// The snapshot files of one folder, naturally ordered.
/// @throws phm::invalid_argument if `folder` is not a directory, is empty, or nothing matches.
[[nodiscard]] std::vector<std::filesystem::path> snapshot_files(const std::filesystem::path& folder,
                                                                std::string_view pattern);

/// The selected channels of one snapshot file, one column per channel (L samples × C).
/// @throws phm::invalid_argument naming the file and line on a non-numeric or non-finite value, a row
///         with a different field count, a column index out of range or an unknown column name.
[[nodiscard]] Matrix read_snapshot(const std::filesystem::path& file, const std::vector<std::string>& columns);

/**
 * @brief Read every folder (one unit each, named by the folder) and featurise every snapshot.
 *
 * Features of all files are computed in parallel (std::thread, one task per file); each task writes
 * its own row, so the result is identical for any thread count. Feature names are
 * `<prefix>_<feature>` for every channel in order, e.g. c5_rms, c5_peak, c6_rms, ...
 *
 * @throws phm::invalid_argument on invalid options, an empty folder, no matching file, a unit with a
 *         single snapshot, a file with a different field count than the first file of its unit,
 *         or any error of read_snapshot() (the first failing file in order is reported).
 */
[[nodiscard]] prognostics::Fleet read_snapshot_folders(const std::vector<std::filesystem::path>& folders,
                                                 const SnapshotOptions& options = {});

}  // namespace phm::fleet

#endif  // PHM_FLEET_SNAPSHOTS_HPP
