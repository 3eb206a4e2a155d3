// phm::sweep design — the "phm.sweep" document: a base configuration and the points that vary
// it, each point a set of dotted-path overrides of the "phm.pipeline" document (docs/sweep.md).
#ifndef PHM_SWEEP_DESIGN_HPP
#define PHM_SWEEP_DESIGN_HPP

#include <phm/pipeline.hpp>

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace phm::sweep {

/// Most points one design may span (a typo in a grid must not allocate for hours).
inline constexpr std::size_t max_points = 1'000'000;

/// A parsed sweep: the full base document and the expanded points, in run order.
struct Design {
  std::string description;
  /// The complete "phm.pipeline" document every point starts from: the reference configuration
  /// (paper_config()) with the design's "base" merged in (RFC 7386 merge patch), every key present.
  nlohmann::json base;
  /// Dotted paths of the varied keys, in column order (sorted; see docs/sweep.md).
  std::vector<std::string> parameters;
  /// points[i][k] is the value of parameters[k] at point i.
  std::vector<std::vector<nlohmann::json>> points;
  /// Thresholds of the claims checker for every point (the design's "claims" block).
  pipeline::ClaimThresholds claims{};
};

/**
 * @brief Parse a "phm.sweep" document (docs/sweep.md, docs/file_formats.md).
 *
 * Blocks that span points: "grid" (path → list of values; the Cartesian product, last path
 * fastest), "points" (a list of {path: value} objects sharing one set of paths), "random" and
 * "latin_hypercube" ({"count", "seed", "ranges": {path: [lo, hi]}}; uniform draws, or McKay,
 * Beckman & Conover (1979) Latin-hypercube strata, from core/random.hpp's xoshiro256**). Several
 * blocks combine as the Cartesian product of their point sets, in the order grid, points,
 * random, latin_hypercube; no design block gives one point (the base alone).
 * @throws phm::invalid_argument naming the key: unknown keys, a path that is not in the base
 *         document ("grid.scenario.alpha_nois: no such key ..."), a path given twice, an empty
 *         list, a bad range, more than max_points points, or a base the pipeline refuses.
 */
[[nodiscard]] Design design_from_json(const nlohmann::json& doc);

/// The expanded design as a "phm.sweep" document (full base, every point listed): read back by
/// design_from_json it gives the same points. `phm sweep` writes it as DIR/design.json.
[[nodiscard]] nlohmann::json design_to_json(const Design& design);

/// Address of `path` (dot-separated object keys; a non-negative integer steps into an array) in
/// `doc`. @throws phm::invalid_argument "<where>.<path>: no such key ..." naming the first missing
/// part and the keys that exist there.
[[nodiscard]] nlohmann::json& at_dotted_path(nlohmann::json& doc, std::string_view path, std::string_view where);

/// The "phm.pipeline" document of point `index`: the base with that point's values set.
[[nodiscard]] nlohmann::json point_document(const Design& design, std::size_t index);

/// The pipeline configuration of point `index`, run single-threaded (the sweep runs points in
/// parallel; pipeline results do not depend on the thread count).
/// @throws phm::invalid_argument when the pipeline refuses the point's values (naming the key).
[[nodiscard]] pipeline::Config point_config(const Design& design, std::size_t index);

/// A parameter value as one CSV cell: numbers in shortest round-trip form, text as is.
[[nodiscard]] std::string format_value(const nlohmann::json& value);

}  // namespace phm::sweep

#endif  // PHM_SWEEP_DESIGN_HPP
