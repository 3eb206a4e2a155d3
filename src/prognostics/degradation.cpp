// phm::prognostics: the conjugate line, exponential and linear degradation models.
#include <phm/prognostics/degradation.hpp>
#include <phm/prognostics/indicator.hpp>

#include "json_util.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>

namespace phm::prognostics {

RulDistribution summarize_rul_samples(std::vector<double> samples, double age, const PredictSettings& settings) {
  constexpr const char* where = "phm::prognostics::summarize_rul_samples";
  PHM_CHECK(!samples.empty(), where, "no samples");
  PHM_CHECK(settings.level > 0 && settings.level < 1, where, "level must be in (0, 1), got ", settings.level);
  RulDistribution d;
  d.level = settings.level;
  double finite_sum = 0;
  std::size_t finite = 0;
  for (const double s : samples)
    if (std::isfinite(s)) {
      finite_sum += s;
      ++finite;
    }
  d.probability_beyond_horizon = 1.0 - static_cast<double>(finite) / static_cast<double>(samples.size());
  d.mean = finite > 0 ? finite_sum / static_cast<double>(finite) : infinity;
  d.lower = quantile_with_infinity(samples, (1 - settings.level) / 2);
  d.upper = quantile_with_infinity(samples, (1 + settings.level) / 2);
  PHM_CHECK(settings.point_quantile > 0 && settings.point_quantile < 1, where, "point_quantile must be in (0, 1), got ",
            settings.point_quantile);
  d.median = quantile_with_infinity(samples, 0.5);
  d.point = quantile_with_infinity(samples, settings.point_quantile);
  if (settings.quantile_grid > 0) {
    std::sort(samples.begin(), samples.end());  // one sort for the whole grid (same interpolation as above)
    const double last = static_cast<double>(samples.size() - 1);
    for (Index k = 0; k < settings.quantile_grid; ++k) {
      const double pos = (static_cast<double>(k) + 0.5) / static_cast<double>(settings.quantile_grid) * last;
      const auto lo = static_cast<std::size_t>(std::floor(pos));
      const std::size_t hi = std::min(lo + 1, samples.size() - 1);
      const double frac = pos - static_cast<double>(lo);
      const bool inf = std::isinf(samples[lo]) || (std::isinf(samples[hi]) && frac > 0);
      d.quantiles.push_back(inf ? infinity : samples[lo] + frac * (samples[hi] - samples[lo]));
    }
  }
  if (std::isinf(d.point)) d.point = std::isfinite(settings.horizon) ? std::max(0.0, settings.horizon - age) : infinity;
  if (std::isinf(d.median)) {
    d.status = RulStatus::beyond_horizon;
    d.median = std::isfinite(settings.horizon) ? std::max(0.0, settings.horizon - age) : infinity;
    d.upper = infinity;
  }
  return d;
}

// ---------------------------------------------------------------- BayesianLine

BayesianLine::BayesianLine(Eigen::Vector2d prior_mean, Eigen::Matrix2d prior_cov, double noise_var, double time_scale)
    : prior_mean_(std::move(prior_mean)), prior_cov_(std::move(prior_cov)), noise_var_(noise_var), time_scale_(time_scale) {
  constexpr const char* where = "phm::prognostics::BayesianLine";
  PHM_CHECK(noise_var > 0 && std::isfinite(noise_var), where, "noise variance must be positive, got ", noise_var);
  PHM_CHECK(time_scale > 0 && std::isfinite(time_scale), where, "time scale must be positive, got ", time_scale);
  PHM_CHECK(prior_cov_.llt().info() == Eigen::Success && prior_cov_.allFinite() && prior_mean_.allFinite(), where,
            "the prior covariance must be positive definite");
}

void BayesianLine::update(double t, double y) {
  const double u = t / time_scale_;
  n_ += 1;
  su_ += u;
  suu_ += u * u;
  sy_ += y;
  suy_ += u * y;
}

void BayesianLine::reset() { n_ = su_ = suu_ = sy_ = suy_ = 0; }

Eigen::Matrix2d BayesianLine::covariance() const {
  Eigen::Matrix2d precision = prior_cov_.inverse();
  precision(0, 0) += n_ / noise_var_;
  precision(0, 1) += su_ / noise_var_;
  precision(1, 0) += su_ / noise_var_;
  precision(1, 1) += suu_ / noise_var_;
  return precision.inverse();
}

Eigen::Vector2d BayesianLine::mean() const {
  const Eigen::Vector2d h = prior_cov_.inverse() * prior_mean_ + Eigen::Vector2d(sy_, suy_) / noise_var_;
  return covariance() * h;
}

nlohmann::json BayesianLine::to_json() const {
  return {{"prior_mean", {prior_mean_[0], prior_mean_[1]}},
          {"prior_cov", {prior_cov_(0, 0), prior_cov_(0, 1), prior_cov_(1, 1)}},
          {"noise_var", noise_var_},
          {"time_scale", time_scale_},
          {"state", {{"n", n_}, {"sum_u", su_}, {"sum_uu", suu_}, {"sum_y", sy_}, {"sum_uy", suy_}}}};
}

BayesianLine BayesianLine::from_json(const nlohmann::json& j, const char* where) {
  const Vector m = detail::read_vector(j, "prior_mean", where);
  const Vector c = detail::read_vector(j, "prior_cov", where);
  PHM_CHECK(m.size() == 2 && c.size() == 3, where, "prior_mean needs 2 and prior_cov 3 (upper triangle) entries");
  Eigen::Matrix2d cov;
  cov << c[0], c[1], c[1], c[2];
  BayesianLine line(m, cov, detail::read_number(j, "noise_var", where), detail::read_number(j, "time_scale", where));
  const auto& s = detail::member(j, "state", where);
  line.n_ = detail::read_number(s, "n", where);
  line.su_ = detail::read_number(s, "sum_u", where);
  line.suu_ = detail::read_number(s, "sum_uu", where);
  line.sy_ = detail::read_number(s, "sum_y", where);
  line.suy_ = detail::read_number(s, "sum_uy", where);
  return line;
}

BayesianLine BayesianLine::from_tracks(const std::vector<Vector>& times, const std::vector<Vector>& ys,
                                       double time_scale, double ridge) {
  constexpr const char* where = "phm::prognostics::BayesianLine::from_tracks";
  PHM_CHECK(times.size() >= 2 && ys.size() == times.size(), where, "need >= 2 training tracks, got ", times.size());
  Matrix coef(2, static_cast<Index>(times.size()));
  double rss = 0, dof = 0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    Matrix X(times[k].size(), 2);
    X.col(0).setOnes();
    X.col(1) = times[k] / time_scale;
    const Eigen::Vector2d ab = (X.transpose() * X).ldlt().solve(X.transpose() * ys[k]);
    coef.col(static_cast<Index>(k)) = ab;
    rss += (ys[k] - X * ab).squaredNorm();
    dof += static_cast<double>(times[k].size()) - 2.0;
  }
  const Eigen::Vector2d mu = coef.rowwise().mean();
  const Matrix centred = coef.colwise() - mu;
  Eigen::Matrix2d cov = centred * centred.transpose() / static_cast<double>(coef.cols() - 1);
  cov += ridge * Eigen::Matrix2d::Identity();
  return BayesianLine(mu, cov, std::max(rss / std::max(dof, 1.0), 1e-12), time_scale);
}

std::vector<double> line_crossing_rul(const BayesianLine& line, const std::vector<double>& levels, double age,
                                      const PredictSettings& settings) {
  PHM_CHECK(!levels.empty() && settings.samples > 0, "phm::prognostics::line_crossing_rul",
            "need thresholds and a positive sample count");
  const Eigen::Vector2d mu = line.mean();
  const Eigen::Matrix2d L = line.covariance().llt().matrixL();
  Rng rng(settings.seed);
  std::vector<double> rul(static_cast<std::size_t>(settings.samples));
  for (auto& r : rul) {
    // Two statements, not two constructor arguments: the order in which arguments are evaluated
    // is unspecified (g++ took the second first, clang++ the first), and the draws must not depend
    // on the compiler. The order kept is g++'s, so earlier results are unchanged.
    const double z1 = standard_normal(rng);
    const double z0 = standard_normal(rng);
    const Eigen::Vector2d z(z0, z1);
    const Eigen::Vector2d ab = mu + L * z;
    const double level = levels.size() == 1 ? levels[0] : levels[uniform_index(rng, levels.size())];
    const double t_cross = ab[1] > 0 ? line.time_scale() * (level - ab[0]) / ab[1] : infinity;
    r = t_cross > settings.horizon ? infinity : std::max(0.0, t_cross - age);
  }
  return rul;
}

// ---------------------------------------------------------------- exponential

namespace {

void check_tracks(const std::vector<DegradationTrack>& tracks, const char* where) {
  PHM_CHECK(tracks.size() >= 2, where, "need >= 2 training tracks, got ", tracks.size());
  for (std::size_t k = 0; k < tracks.size(); ++k) {
    PHM_CHECK(tracks[k].time.size() >= 3 && tracks[k].value.size() == tracks[k].time.size(), where, "track ", k,
              " needs >= 3 matching rows (time ", tracks[k].time.size(), ", value ", tracks[k].value.size(), ")");
    check_all_finite(tracks[k].value, where, "track value");
  }
}

double longest_life(const std::vector<DegradationTrack>& tracks) {
  double t = 0;
  for (const auto& tr : tracks) t = std::max(t, tr.time[tr.time.size() - 1]);
  return t > 0 ? t : 1.0;
}

}  // namespace

namespace {

// Profile log-likelihood of φ for the shifted log-normal model: with per-unit least-squares lines
// on log(S − φ), log L(φ) = −Σ log(S_i − φ) − (n/2) log σ̂²(φ) (the Jacobian of the log transform
// makes values of φ comparable). @returns -inf when some S_i <= φ.
double phi_profile(const std::vector<DegradationTrack>& tracks, double phi) {
  double rss = 0, jacobian = 0, n = 0;
  for (const auto& tr : tracks) {
    if (tr.value.minCoeff() <= phi) return -infinity;
    const Vector y = (tr.value.array() - phi).log().matrix();
    Matrix X(tr.time.size(), 2);
    X.col(0).setOnes();
    X.col(1) = tr.time / tr.time[tr.time.size() - 1];
    const Eigen::Vector2d ab = (X.transpose() * X).ldlt().solve(X.transpose() * y);
    rss += (y - X * ab).squaredNorm();
    jacobian += y.sum();
    n += static_cast<double>(y.size());
  }
  return -jacobian - 0.5 * n * std::log(std::max(rss / n, 1e-300));
}

// φ maximising the profile over φ = min − δ·range, δ on a logarithmic grid from 1e-3 to 30.
double estimate_phi(const std::vector<DegradationTrack>& tracks, double lo, double range) {
  double best_phi = lo - 0.05 * range, best = -infinity;
  for (int g = 0; g <= 60; ++g) {
    const double phi = lo - range * std::pow(10.0, -3.0 + 4.5 * g / 60.0);
    const double value = phi_profile(tracks, phi);
    if (value > best) {
      best = value;
      best_phi = phi;
    }
  }
  return best_phi;
}

}  // namespace

ExponentialDegradationModel ExponentialDegradationModel::fit(const std::vector<DegradationTrack>& tracks,
                                                             const Options& options) {
  constexpr const char* where = "phm::prognostics::ExponentialDegradationModel::fit";
  check_tracks(tracks, where);
  double lo = infinity, hi = -infinity;
  for (const auto& tr : tracks) {
    lo = std::min(lo, tr.value.minCoeff());
    hi = std::max(hi, tr.value.maxCoeff());
  }
  ExponentialDegradationModel m;
  const double range = hi > lo ? hi - lo : 1.0;
  m.phi_ = std::isnan(options.phi) ? estimate_phi(tracks, lo, range) : options.phi;
  PHM_CHECK(m.phi_ < hi, where, "phi = ", m.phi_, " must lie below the largest training value ", hi);
  m.floor_ = 1e-6 * range;
  std::vector<Vector> times, ys;
  for (const auto& tr : tracks) {
    times.push_back(tr.time);
    ys.push_back(tr.value.unaryExpr([&](double y) { return m.transform(y); }));
  }
  const auto fitted = BayesianLine::from_tracks(times, ys, longest_life(tracks), options.ridge);
  // The per-unit fits estimate E log(S − φ) = log θ − σ²/2 + β t; the model's line is log θ + β t,
  // the target of update() (log(y − φ) + σ²/2), so the prior intercept moves up by σ²/2.
  const Eigen::Vector2d prior = fitted.prior_mean() + Eigen::Vector2d(fitted.noise_var() / 2, 0.0);
  m.line_ = BayesianLine(prior, fitted.prior_cov(), fitted.noise_var(), fitted.time_scale());
  return m;
}

double ExponentialDegradationModel::transform(double y) const noexcept { return std::log(std::max(y - phi_, floor_)); }

template <class Derived>
void ConjugateLineModel<Derived>::read_line_json(const nlohmann::json& j, const char* where) {
  age_ = detail::read_number(j, "age", where);
  line_ = BayesianLine::from_json(detail::member(j, "line", where), where);
}

template class ConjugateLineModel<ExponentialDegradationModel>;
template class ConjugateLineModel<LinearDegradationModel>;

nlohmann::json ExponentialDegradationModel::to_json() const {
  auto j = line_json();
  j["model"] = name();
  j["phi"] = phi_;
  j["floor"] = floor_;
  return j;
}

ExponentialDegradationModel ExponentialDegradationModel::from_json(const nlohmann::json& j) {
  constexpr const char* where = "phm::prognostics::ExponentialDegradationModel::from_json";
  ExponentialDegradationModel m;
  m.phi_ = detail::read_number(j, "phi", where);
  m.floor_ = detail::read_number(j, "floor", where);
  m.read_line_json(j, where);
  return m;
}

// ---------------------------------------------------------------- linear

LinearDegradationModel LinearDegradationModel::fit(const std::vector<DegradationTrack>& tracks, const Options& options) {
  check_tracks(tracks, "phm::prognostics::LinearDegradationModel::fit");
  std::vector<Vector> times, ys;
  for (const auto& tr : tracks) {
    times.push_back(tr.time);
    ys.push_back(tr.value);
  }
  LinearDegradationModel m;
  m.line_ = BayesianLine::from_tracks(times, ys, longest_life(tracks), options.ridge);
  return m;
}

nlohmann::json LinearDegradationModel::to_json() const {
  auto j = line_json();
  j["model"] = name();
  return j;
}

LinearDegradationModel LinearDegradationModel::from_json(const nlohmann::json& j) {
  constexpr const char* where = "phm::prognostics::LinearDegradationModel::from_json";
  LinearDegradationModel m;
  m.read_line_json(j, where);
  return m;
}

}  // namespace phm::prognostics
