// phm::prognostics: similarity-based RUL.
#include <phm/prognostics/similarity.hpp>

#include "json_util.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace phm::prognostics {

namespace {

// Linear interpolation of (time, value) at t; clamped to the ends.
double interpolate(const DegradationTrack& tr, double t) {
  const Index n = tr.time.size();
  if (t <= tr.time[0]) return tr.value[0];
  if (t >= tr.time[n - 1]) return tr.value[n - 1];
  const auto it = std::upper_bound(tr.time.data(), tr.time.data() + n, t);
  const Index k = static_cast<Index>(it - tr.time.data()) - 1;
  const double f = (t - tr.time[k]) / (tr.time[k + 1] - tr.time[k]);
  return tr.value[k] + f * (tr.value[k + 1] - tr.value[k]);
}

}  // namespace

SimilarityModel SimilarityModel::fit(const std::vector<DegradationTrack>& tracks, const Options& options) {
  constexpr const char* where = "phm::prognostics::SimilarityModel::fit";
  PHM_CHECK(!tracks.empty(), where, "need >= 1 training track");
  PHM_CHECK(options.window_points >= 2 && options.grid_points >= 2 && options.neighbours >= 0 &&
                options.relative_spread >= 0,
            where, "window_points and grid_points must be >= 2, neighbours and relative_spread >= 0");
  for (std::size_t k = 0; k < tracks.size(); ++k)
    PHM_CHECK(tracks[k].time.size() >= 2 && tracks[k].value.size() == tracks[k].time.size(), where, "track ", k,
              " needs >= 2 matching rows");
  SimilarityModel m;
  m.training_ = tracks;
  m.options_ = options;
  return m;
}

void SimilarityModel::update(double t, double y) {
  time_.push_back(t);
  value_.push_back(y);
}

void SimilarityModel::reset() {
  time_.clear();
  value_.clear();
}

std::pair<double, double> SimilarityModel::match(std::size_t j) const {
  const auto& tr = training_[j];
  const std::size_t n = time_.size();
  const std::size_t w = std::min<std::size_t>(n, static_cast<std::size_t>(options_.window_points));
  std::vector<std::size_t> rows(w);  // evenly spread over the history, always including the last row
  for (std::size_t i = 0; i < w; ++i) rows[i] = w == 1 ? n - 1 : (n - 1) - (n - 1) * (w - 1 - i) / (w - 1);
  const double t_now = time_.back(), span = t_now - time_[rows.front()];
  const Index m = tr.time.size();
  const double t_end = tr.time[m - 1];
  const double first = std::min(tr.time[0] + span, t_end);
  std::pair<double, double> best{infinity, 0.0};
  const Index grid = options_.grid_points;
  for (Index g = 0; g < grid; ++g) {
    const double tau = first + (t_end - first) * static_cast<double>(g) / static_cast<double>(grid - 1);
    double d = 0;
    for (const auto i : rows) {
      const double r = value_[i] - interpolate(tr, tau - (t_now - time_[i]));
      d += r * r;
    }
    d /= static_cast<double>(w);
    if (d < best.first) best = {d, t_end - tau};
  }
  return best;
}

RulDistribution SimilarityModel::predict(const PredictSettings& settings) const {
  PHM_CHECK(!time_.empty(), "phm::prognostics::SimilarityModel::predict", "no observation yet");
  std::vector<std::pair<double, double>> matches;
  for (std::size_t j = 0; j < training_.size(); ++j) matches.push_back(match(j));
  std::sort(matches.begin(), matches.end());
  const std::size_t k = std::min(matches.size(), options_.neighbours > 0 ? static_cast<std::size_t>(options_.neighbours)
                                                                         : (matches.size() + 1) / 2);
  const double d_min = std::max(matches.front().first, 1e-12);
  std::vector<double> weight(k), rul(k);
  double mean = 0, total = 0;
  for (std::size_t i = 0; i < k; ++i) {
    weight[i] = std::exp(-matches[i].first / (2 * d_min));
    rul[i] = matches[i].second;
    total += weight[i];
    mean += weight[i] * rul[i];
  }
  mean /= total;
  double var = 0;
  for (std::size_t i = 0; i < k; ++i) var += weight[i] * (rul[i] - mean) * (rul[i] - mean) / total;
  const double bandwidth = 1.06 * std::sqrt(var) * std::pow(static_cast<double>(k), -0.2);
  std::vector<double> cumulative(k);
  std::partial_sum(weight.begin(), weight.end(), cumulative.begin());
  Rng rng(settings.seed);
  std::vector<double> samples(static_cast<std::size_t>(settings.samples));
  const double beyond = settings.horizon - age();
  for (auto& s : samples) {
    const double u = uniform01(rng) * total;
    const auto i = static_cast<std::size_t>(std::lower_bound(cumulative.begin(), cumulative.end(), u) - cumulative.begin());
    const std::size_t c = std::min(i, k - 1);
    const double h = bandwidth + options_.relative_spread * rul[c];
    s = std::max(0.0, rul[c] + h * standard_normal(rng));
    if (s > beyond) s = infinity;
  }
  return summarize_rul_samples(std::move(samples), age(), settings);
}

nlohmann::json SimilarityModel::to_json() const {
  auto units = nlohmann::json::array();
  for (const auto& tr : training_)
    units.push_back({{"time", detail::vector_to_json(tr.time)}, {"value", detail::vector_to_json(tr.value)}});
  return {{"model", name()},
          {"neighbours", options_.neighbours},
          {"window_points", options_.window_points},
          {"grid_points", options_.grid_points},
          {"relative_spread", options_.relative_spread},
          {"training", units},
          {"state", {{"time", time_}, {"value", value_}}}};
}

SimilarityModel SimilarityModel::from_json(const nlohmann::json& j) {
  constexpr const char* where = "phm::prognostics::SimilarityModel::from_json";
  Options o;
  o.neighbours = static_cast<Index>(detail::read_number(j, "neighbours", where));
  o.window_points = static_cast<Index>(detail::read_number(j, "window_points", where));
  o.grid_points = static_cast<Index>(detail::read_number(j, "grid_points", where));
  o.relative_spread = detail::read_number(j, "relative_spread", where);
  std::vector<DegradationTrack> tracks;
  for (const auto& u : detail::member(j, "training", where))
    tracks.push_back({detail::read_vector(u, "time", where), detail::read_vector(u, "value", where)});
  auto m = fit(tracks, o);
  const auto& state = detail::member(j, "state", where);
  m.time_ = detail::to_std(detail::read_vector(state, "time", where));
  m.value_ = detail::to_std(detail::read_vector(state, "value", where));
  PHM_CHECK(m.time_.size() == m.value_.size(), where, "state time and value differ in length");
  return m;
}

}  // namespace phm::prognostics
