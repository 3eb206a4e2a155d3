// The "phm.sweep" design document (include/phm/sweep/design.hpp, docs/sweep.md).
#include <phm/io.hpp>
#include <phm/sweep/design.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numeric>
#include <set>

namespace phm::sweep {

using nlohmann::json;

namespace {

/// One block's points: the paths it sets and, per point, their values.
struct Block {
  std::vector<std::string> paths;
  std::vector<std::vector<json>> points;
};

std::string keys_of(const json& node) {
  if (node.is_array()) return "an array of " + std::to_string(node.size()) + " elements";
  std::string keys;
  for (const auto& [key, value] : node.items()) keys += (keys.empty() ? "" : ", ") + key;
  return keys.empty() ? "no keys" : "keys: " + keys;
}

bool array_index(std::string_view part, std::size_t& index) {
  const auto r = std::from_chars(part.data(), part.data() + part.size(), index);
  return r.ec == std::errc() && r.ptr == part.data() + part.size();
}

std::size_t checked_product(std::size_t a, std::size_t b, std::string_view where) {
  PHM_CHECK(b == 0 || a <= max_points / b, where, "the design spans more than ", max_points, " points");
  return a * b;
}

/// "grid": {path: [v0, v1, ...], ...}: the Cartesian product, last path (in key order) fastest.
Block read_grid(const json& grid) {
  PHM_CHECK(grid.is_object() && !grid.empty(), "grid", "must be an object of path: [values] with at least one path");
  Block b;
  std::size_t n = 1;
  for (const auto& [path, values] : grid.items()) {
    PHM_CHECK(values.is_array() && !values.empty(), "grid." + path, "must be a non-empty list of values");
    b.paths.push_back(path);
    n = checked_product(n, values.size(), "grid");
  }
  b.points.assign(n, {});
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t rest = i;
    std::vector<json> point(b.paths.size());
    for (std::size_t k = b.paths.size(); k-- > 0;) {
      const json& values = grid.at(b.paths[k]);
      point[k] = values[rest % values.size()];
      rest /= values.size();
    }
    b.points[i] = std::move(point);
  }
  return b;
}

/// "points": [{path: value, ...}, ...], every object with the same paths.
Block read_points(const json& list) {
  PHM_CHECK(list.is_array() && !list.empty(), "points", "must be a non-empty list of {path: value} objects");
  PHM_CHECK(list.size() <= max_points, "points", "more than ", max_points, " points");
  Block b;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const json& p = list[i];
    const std::string where = "points[" + std::to_string(i) + "]";
    PHM_CHECK(p.is_object() && !p.empty(), where, "must be a non-empty object of path: value");
    if (i == 0)
      for (const auto& [path, value] : p.items()) b.paths.push_back(path);
    std::vector<json> point;
    for (const auto& [path, value] : p.items()) {
      PHM_CHECK(std::find(b.paths.begin(), b.paths.end(), path) != b.paths.end(), where + "." + path,
                "is not set by points[0]; every point must set the same paths");
      point.push_back(value);
    }
    PHM_CHECK(point.size() == b.paths.size(), where, "sets ", point.size(), " paths, points[0] sets ", b.paths.size());
    b.points.push_back(std::move(point));
  }
  return b;
}

/// "random" / "latin_hypercube": {"count": n, "seed": s, "ranges": {path: [lo, hi]}}.
Block read_sampled(const json& j, const std::string& name, bool latin) {
  io::JsonReader r(j, name);
  const auto count = static_cast<std::size_t>(r.integer("count", 0, 1, static_cast<std::int64_t>(max_points)));
  const std::uint64_t seed = r.seed("seed", default_seed);
  const json* ranges = r.find("ranges");
  r.finish();
  PHM_CHECK(ranges && ranges->is_object() && !ranges->empty(), name + ".ranges",
            "must be an object of path: [lo, hi] with at least one path");
  Block b;
  std::vector<std::pair<double, double>> bounds;
  for (const auto& [path, range] : ranges->items()) {
    const std::string where = name + ".ranges." + path;
    PHM_CHECK(range.is_array() && range.size() == 2 && range[0].is_number() && range[1].is_number(), where,
              "must be [lo, hi], got ", range.dump());
    const double lo = range[0].get<double>(), hi = range[1].get<double>();
    PHM_CHECK(std::isfinite(lo) && std::isfinite(hi) && lo < hi, where, "needs finite lo < hi, got [", lo, ", ", hi, "]");
    b.paths.push_back(path);
    bounds.emplace_back(lo, hi);
  }
  b.points.assign(count, std::vector<json>(bounds.size()));
  Rng rng(seed);
  for (std::size_t k = 0; k < bounds.size(); ++k) {
    // Latin hypercube: one draw in each of `count` equal strata, strata shuffled per dimension.
    std::vector<std::size_t> strata(count);
    std::iota(strata.begin(), strata.end(), std::size_t{0});
    if (latin)
      for (std::size_t i = count; i > 1; --i) std::swap(strata[i - 1], strata[uniform_index(rng, i)]);
    const auto [lo, hi] = bounds[k];
    for (std::size_t i = 0; i < count; ++i) {
      const double u = latin ? (static_cast<double>(strata[i]) + uniform01(rng)) / static_cast<double>(count)
                             : uniform01(rng);
      b.points[i][k] = lo + u * (hi - lo);
    }
  }
  return b;
}

/// The Cartesian product of the blocks' point sets (first block slowest).
void combine(Design& d, const std::vector<Block>& blocks) {
  std::size_t n = 1;
  for (const auto& b : blocks) {
    n = checked_product(n, b.points.size(), "design");
    for (const auto& p : b.paths) {
      PHM_CHECK(std::find(d.parameters.begin(), d.parameters.end(), p) == d.parameters.end(), p,
                "is varied by two blocks of the design");
      d.parameters.push_back(p);
    }
  }
  d.points.assign(n, {});
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t rest = i;
    std::vector<json> point;
    std::vector<std::size_t> pick(blocks.size());
    for (std::size_t b = blocks.size(); b-- > 0;) {
      pick[b] = rest % blocks[b].points.size();
      rest /= blocks[b].points.size();
    }
    for (std::size_t b = 0; b < blocks.size(); ++b)
      for (const auto& v : blocks[b].points[pick[b]]) point.push_back(v);
    d.points[i] = std::move(point);
  }
}

/// The reference configuration with `base` merged in, as the full (every key) document.
json full_base(const json* base) {
  json doc = pipeline::config_to_json(pipeline::paper_config());
  if (base) {
    PHM_CHECK(base->is_object(), "base", "must be an object (a partial phm.pipeline document)");
    doc.merge_patch(*base);
  }
  try {
    return pipeline::config_to_json(pipeline::config_from_json(doc));
  } catch (const invalid_argument& e) {
    detail::raise<invalid_argument>("base: ", e.what());
  }
}

pipeline::ClaimThresholds read_claims(const json& j) {
  io::JsonReader r(j, "claims");
  pipeline::ClaimThresholds t;
  t.min_spearman = r.number("min_spearman", t.min_spearman, -1.0, 1.0);
  t.min_components = r.integer("min_components", t.min_components, 1, 64);
  t.false_alarm_factor = r.positive("false_alarm_factor", t.false_alarm_factor);
  t.severe_rul = r.number("severe_rul", t.severe_rul, 0.0, 1.0);
  t.severe_rul_tolerance = r.number("severe_rul_tolerance", t.severe_rul_tolerance, 0.0, 1.0);
  r.finish();
  return t;
}

}  // namespace

json& at_dotted_path(json& doc, std::string_view path, std::string_view where) {
  PHM_CHECK(!path.empty(), where, "an empty path");
  json* node = &doc;
  std::string walked;
  for (std::size_t begin = 0; begin <= path.size();) {
    const std::size_t dot = std::min(path.find('.', begin), path.size());
    const std::string part(path.substr(begin, dot - begin));
    const std::string here = walked.empty() ? std::string("the document") : walked;
    walked += (walked.empty() ? "" : ".") + part;
    std::size_t index = 0;
    if (node->is_object() && node->contains(part)) {
      node = &(*node)[part];
    } else if (node->is_array() && array_index(part, index) && index < node->size()) {
      node = &(*node)[index];
    } else {
      detail::raise<invalid_argument>(where, where.empty() ? "" : ".", path, ": no such key in the phm.pipeline document ('",
                                      part, "' is not in ", here, (node->is_structured() ? ", which has " + keys_of(*node) : std::string(", a value")),
                                      ")");
    }
    begin = dot + 1;
  }
  return *node;
}

Design design_from_json(const json& doc) {
  // "version" may be left out (the form of docs/sweep.md): version 1.
  if (doc.is_object() && !doc.contains("version")) {
    json versioned = doc;
    versioned["version"] = 1;
    return design_from_json(versioned);
  }
  io::check_format(doc, "phm.sweep", 1, "sweep design");
  io::JsonReader r(doc, "");
  r.find("format");
  r.find("version");
  Design d;
  d.description = r.text("description", "");
  d.base = full_base(r.find("base"));
  if (const json* c = r.find("claims")) d.claims = read_claims(*c);
  std::vector<Block> blocks;
  if (const json* g = r.find("grid")) blocks.push_back(read_grid(*g));
  if (const json* p = r.find("points")) blocks.push_back(read_points(*p));
  if (const json* s = r.find("random")) blocks.push_back(read_sampled(*s, "random", false));
  if (const json* s = r.find("latin_hypercube")) blocks.push_back(read_sampled(*s, "latin_hypercube", true));
  r.finish();
  static const char* const names[] = {"grid", "points", "random", "latin_hypercube"};
  std::size_t name_at = 0;
  for (const auto& b : blocks) {
    while (!doc.contains(names[name_at])) ++name_at;
    json probe = d.base;
    for (const auto& p : b.paths) (void)at_dotted_path(probe, p, names[name_at]);
    ++name_at;
  }
  combine(d, blocks);
  return d;
}

json design_to_json(const Design& d) {
  json points = json::array();
  for (const auto& p : d.points) {
    json o = json::object();
    for (std::size_t k = 0; k < d.parameters.size(); ++k) o[d.parameters[k]] = p[k];
    points.push_back(std::move(o));
  }
  json doc = {{"format", "phm.sweep"}, {"version", 1}, {"base", d.base}};
  if (!d.description.empty()) doc["description"] = d.description;
  doc["claims"] = {{"min_spearman", d.claims.min_spearman},
                   {"min_components", d.claims.min_components},
                   {"false_alarm_factor", d.claims.false_alarm_factor},
                   {"severe_rul", d.claims.severe_rul},
                   {"severe_rul_tolerance", d.claims.severe_rul_tolerance}};
  if (!d.parameters.empty()) doc["points"] = std::move(points);
  return doc;
}

json point_document(const Design& d, std::size_t index) {
  PHM_CHECK(index < d.points.size(), "phm::sweep::point_document", "index ", index, " >= ", d.points.size(), " points");
  json doc = d.base;
  for (std::size_t k = 0; k < d.parameters.size(); ++k) at_dotted_path(doc, d.parameters[k], "") = d.points[index][k];
  return doc;
}

pipeline::Config point_config(const Design& d, std::size_t index) {
  auto config = pipeline::config_from_json(point_document(d, index));
  config.threads = 1;
  config.simulation.scenario.threads = 1;
  return config;
}

std::string format_value(const json& v) {
  if (v.is_number_float()) return io::format_number(v.get<double>());
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

}  // namespace phm::sweep
