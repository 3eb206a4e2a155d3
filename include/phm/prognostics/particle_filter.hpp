// phm::prognostics — a bootstrap particle filter over any state-space model (Gordon, Salmond &
// Smith 1993; Arulampalam et al. 2002, Algorithm 4) with systematic resampling (Kitagawa 1996),
// and the degradation model built on it (ProgPy-style state estimation + Monte-Carlo prediction).
#ifndef PHM_PROGNOSTICS_PARTICLE_FILTER_HPP
#define PHM_PROGNOSTICS_PARTICLE_FILTER_HPP

#include <phm/prognostics/degradation.hpp>

#include <Eigen/Core>

#include <concepts>
#include <vector>

namespace phm::prognostics {

/// A state-space model x_k = f(x_{k−1}, dt, w_k), y_k ~ p(y | x_k) for the particle filter.
template <class M>
concept StateSpaceModel = requires(const M m, const typename M::State& x, Rng& rng, double dt, double y) {
  typename M::State;  // a fixed-size Eigen column vector
  { m.sample_initial(rng) } -> std::same_as<typename M::State>;
  { m.propagate(x, dt, rng) } -> std::same_as<typename M::State>;
  { m.log_likelihood(x, y) } -> std::convertible_to<double>;
};

/// Systematic resampling (Kitagawa 1996): n indices from normalised `weights` with one uniform u ~ U[0, 1/n).
[[nodiscard]] std::vector<Index> systematic_resample(const std::vector<double>& weights, double u);

/**
 * @brief Bootstrap particle filter: update(dt, y) propagates every particle through the model's
 *        transition, multiplies its weight by p(y | x) and resamples systematically when the
 *        effective sample size 1/Σw² falls below resample_fraction·N. Step k draws from the stream
 *        derive_seed(seed, k), so the filter is reproducible and its state (particles, weights,
 *        step) is all that needs saving.
 */
template <StateSpaceModel M>
class ParticleFilter {
 public:
  using State = typename M::State;
  ParticleFilter(M model, Index particles, std::uint64_t seed, double resample_fraction = 0.5);

  void initialize();                 ///< particles from the model's initial distribution, equal weights
  void update(double dt, double y);  ///< one predict–weight–resample step
  [[nodiscard]] State mean() const;
  [[nodiscard]] Eigen::Matrix<double, State::RowsAtCompileTime, State::RowsAtCompileTime> covariance() const;
  [[nodiscard]] double effective_sample_size() const;
  [[nodiscard]] const std::vector<State>& particles() const noexcept { return particles_; }
  [[nodiscard]] const std::vector<double>& weights() const noexcept { return weights_; }
  [[nodiscard]] std::uint64_t steps() const noexcept { return steps_; }
  [[nodiscard]] const M& model() const noexcept { return model_; }
  /// Restore a saved state. @throws on mismatched sizes.
  void restore(std::vector<State> particles, std::vector<double> weights, std::uint64_t steps);

 private:
  M model_;
  Index n_;
  std::uint64_t seed_;
  double resample_fraction_;
  std::vector<State> particles_;
  std::vector<double> weights_;
  std::uint64_t steps_ = 0;
};

/// Options of ParticleFilterModel::fit().
struct ParticleFilterOptions {
  Index particles = 1000;
  double level_diffusion = 0.05;  ///< q_z = level_diffusion·σ² per time_scale
  double rate_diffusion = 0.5;    ///< q_b = rate_diffusion·prior var(b) per time_scale
  std::uint64_t seed = default_seed;
};

/**
 * @brief Nonlinear state-space degradation model: state x = (z, b), z = log(S − φ) the log of the
 *        indicator's excess over φ, b its growth rate per `time_scale`:
 *          z_k = z_{k−1} + b_{k−1}·dt/T + √(q_z dt/T)·w₁,   b_k = b_{k−1} + √(q_b dt/T)·w₂,
 *          y_k = φ + e^{z_k} + v_k,  v_k ~ N(0, (σ e^{z_k})² + r₀²)
 *        (multiplicative noise as the exponential model's ε, plus a floor r₀; the observation is
 *        nonlinear in z). The initial (z, b) at age 0 is the exponential model's prior.
 */
struct DegradationStateSpace {
  using State = Eigen::Vector2d;
  Eigen::Vector2d prior_mean = Eigen::Vector2d::Zero();
  Eigen::Matrix2d prior_cov_lower = Eigen::Matrix2d::Identity();  ///< Cholesky factor of the prior covariance
  double phi = 0, time_scale = 1, sigma = 0.1, floor = 1e-3, q_z = 0, q_b = 0;
  [[nodiscard]] State sample_initial(Rng& rng) const;
  [[nodiscard]] State propagate(const State& x, double dt, Rng& rng) const;
  [[nodiscard]] double log_likelihood(const State& x, double y) const;
};

/// The particle-filter degradation model (DegradationModel concept).
class ParticleFilterModel {
 public:
  using Options = ParticleFilterOptions;
  [[nodiscard]] static ParticleFilterModel fit(const std::vector<DegradationTrack>& tracks, const Options& options = {});
  void update(double t, double y);
  void reset();
  [[nodiscard]] double age() const noexcept { return age_; }
  [[nodiscard]] RulDistribution predict(const PredictSettings& settings) const;
  [[nodiscard]] nlohmann::json to_json() const;
  [[nodiscard]] static ParticleFilterModel from_json(const nlohmann::json& j);
  [[nodiscard]] static constexpr std::string_view name() noexcept { return "particle_filter"; }
  [[nodiscard]] const ParticleFilter<DegradationStateSpace>& filter() const noexcept { return filter_; }

 private:
  ParticleFilterModel(DegradationStateSpace model, const Options& options);
  Options options_;
  ParticleFilter<DegradationStateSpace> filter_;
  double age_ = 0;
};

}  // namespace phm::prognostics

#include <phm/prognostics/particle_filter_impl.hpp>

#endif  // PHM_PROGNOSTICS_PARTICLE_FILTER_HPP
