// phm::prognostics: systematic resampling and the particle-filter degradation model.
#include <phm/prognostics/particle_filter.hpp>

#include "json_util.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <numbers>

namespace phm::prognostics {

std::vector<Index> systematic_resample(const std::vector<double>& weights, double u) {
  const std::size_t n = weights.size();
  std::vector<Index> index(n);
  double cumulative = weights.empty() ? 0.0 : weights[0];
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double point = u + static_cast<double>(i) / static_cast<double>(n);
    while (point > cumulative && j + 1 < n) cumulative += weights[++j];
    index[i] = static_cast<Index>(j);
  }
  return index;
}

DegradationStateSpace::State DegradationStateSpace::sample_initial(Rng& rng) const {
  const double z1 = standard_normal(rng), z2 = standard_normal(rng);
  return prior_mean + prior_cov_lower * Eigen::Vector2d(z1, z2);
}

DegradationStateSpace::State DegradationStateSpace::propagate(const State& x, double dt, Rng& rng) const {
  const double u = dt / time_scale;
  const double w1 = standard_normal(rng), w2 = standard_normal(rng);
  return {x[0] + x[1] * u + std::sqrt(q_z * u) * w1, x[1] + std::sqrt(q_b * u) * w2};
}

double DegradationStateSpace::log_likelihood(const State& x, double y) const {
  const double level = std::exp(std::min(x[0], 700.0));
  const double var = sigma * sigma * level * level + floor * floor;
  const double r = y - phi - level;
  return -0.5 * (r * r / var + std::log(2 * std::numbers::pi * var));
}

ParticleFilterModel::ParticleFilterModel(DegradationStateSpace model, const Options& options)
    : options_(options), filter_(std::move(model), options.particles, options.seed) {}

ParticleFilterModel ParticleFilterModel::fit(const std::vector<DegradationTrack>& tracks, const Options& options) {
  constexpr const char* where = "phm::prognostics::ParticleFilterModel::fit";
  PHM_CHECK(options.level_diffusion >= 0 && options.rate_diffusion >= 0, where, "diffusions must be >= 0");
  const auto exponential = ExponentialDegradationModel::fit(tracks);
  const auto& line = exponential.line();
  double lo = infinity, hi = -infinity;
  for (const auto& tr : tracks) {
    lo = std::min(lo, tr.value.minCoeff());
    hi = std::max(hi, tr.value.maxCoeff());
  }
  DegradationStateSpace m;
  m.prior_mean = line.prior_mean();
  m.prior_cov_lower = line.prior_cov().llt().matrixL();
  m.phi = exponential.phi();
  m.time_scale = line.time_scale();
  m.sigma = std::sqrt(line.noise_var());
  m.floor = 0.01 * (hi > lo ? hi - lo : 1.0);
  m.q_z = options.level_diffusion * line.noise_var();
  m.q_b = options.rate_diffusion * line.prior_cov()(1, 1);
  return ParticleFilterModel(m, options);
}

void ParticleFilterModel::update(double t, double y) {
  PHM_CHECK(t >= age_, "phm::prognostics::ParticleFilterModel::update", "time ", t, " is before the current age ", age_);
  filter_.update(t - age_, y);
  age_ = t;
}

void ParticleFilterModel::reset() {
  filter_.initialize();
  age_ = 0;
}

RulDistribution ParticleFilterModel::predict(const PredictSettings& settings) const {
  // Draw the states by systematic resampling of the weights, then follow each state's mean path
  // z(t) = z + b (t − age)/T to the threshold: t* = age + T (log(D − φ) − z)/b for b > 0.
  const auto& model = filter_.model();
  Rng rng(settings.seed);
  const auto n = static_cast<std::size_t>(settings.samples);
  std::vector<double> w(filter_.weights());
  std::vector<Index> pick;
  {
    std::vector<Index> all = systematic_resample(w, uniform01(rng) / static_cast<double>(w.size()));
    pick.resize(n);
    for (auto& p : pick) p = all[uniform_index(rng, all.size())];
  }
  std::vector<double> rul(n);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& x = filter_.particles()[static_cast<std::size_t>(pick[i])];
    const double d = settings.thresholds.size() == 1 ? settings.thresholds[0]
                                                     : settings.thresholds[uniform_index(rng, settings.thresholds.size())];
    const double target = std::log(std::max(d - model.phi, 1e-300));
    double r;
    if (x[0] >= target) r = 0;
    else r = x[1] > 0 ? model.time_scale * (target - x[0]) / x[1] : infinity;
    rul[i] = age_ + r > settings.horizon ? infinity : r;
  }
  return summarize_rul_samples(std::move(rul), age_, settings);
}

nlohmann::json ParticleFilterModel::to_json() const {
  const auto& m = filter_.model();
  auto particles = nlohmann::json::array();
  for (const auto& p : filter_.particles()) particles.push_back({p[0], p[1]});
  return {{"model", name()},
          {"particles", options_.particles},
          {"level_diffusion", options_.level_diffusion},
          {"rate_diffusion", options_.rate_diffusion},
          {"seed", options_.seed},
          {"prior_mean", {m.prior_mean[0], m.prior_mean[1]}},
          {"prior_cov_lower", {m.prior_cov_lower(0, 0), m.prior_cov_lower(1, 0), m.prior_cov_lower(1, 1)}},
          {"phi", m.phi}, {"time_scale", m.time_scale}, {"sigma", m.sigma}, {"floor", m.floor},
          {"q_z", m.q_z}, {"q_b", m.q_b},
          {"state", {{"age", age_}, {"steps", filter_.steps()}, {"weights", filter_.weights()}, {"particles", particles}}}};
}

ParticleFilterModel ParticleFilterModel::from_json(const nlohmann::json& j) {
  constexpr const char* where = "phm::prognostics::ParticleFilterModel::from_json";
  using detail::read_number;
  Options o;
  o.particles = detail::read_count(j, "particles", where, 1, detail::max_monte_carlo_samples);
  PHM_CHECK(o.particles >= 1, where, "particles must be >= 1");
  o.level_diffusion = read_number(j, "level_diffusion", where);
  o.rate_diffusion = read_number(j, "rate_diffusion", where);
  o.seed = detail::read_unsigned(j, "seed", where);
  DegradationStateSpace m;
  const Vector mean = detail::read_vector(j, "prior_mean", where), lower = detail::read_vector(j, "prior_cov_lower", where);
  PHM_CHECK(mean.size() == 2 && lower.size() == 3, where, "prior_mean needs 2 and prior_cov_lower 3 entries");
  m.prior_mean = mean;
  m.prior_cov_lower << lower[0], 0, lower[1], lower[2];
  m.phi = read_number(j, "phi", where);
  m.time_scale = read_number(j, "time_scale", where);
  m.sigma = read_number(j, "sigma", where);
  m.floor = read_number(j, "floor", where);
  m.q_z = read_number(j, "q_z", where);
  m.q_b = read_number(j, "q_b", where);
  ParticleFilterModel model(m, o);
  const auto& s = detail::member(j, "state", where);
  model.age_ = read_number(s, "age", where);
  std::vector<Eigen::Vector2d> particles;
  for (const auto& p : detail::member(s, "particles", where)) {
    PHM_CHECK(p.is_array() && p.size() == 2 && p[0].is_number() && p[1].is_number(), where,
              "\"state.particles\": each particle needs 2 numbers");
    particles.emplace_back(p[0].get<double>(), p[1].get<double>());
  }
  const Vector weights = detail::read_vector(s, "weights", where);
  model.filter_.restore(std::move(particles), detail::to_std(weights), detail::read_unsigned(s, "steps", where));
  return model;
}

}  // namespace phm::prognostics
