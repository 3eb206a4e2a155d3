// Definitions of the ParticleFilter template (declared in particle_filter.hpp).
#ifndef PHM_PROGNOSTICS_PARTICLE_FILTER_IMPL_HPP
#define PHM_PROGNOSTICS_PARTICLE_FILTER_IMPL_HPP

#include <phm/prognostics/particle_filter.hpp>

#include <algorithm>
#include <cmath>

namespace phm::prognostics {

template <StateSpaceModel M>
ParticleFilter<M>::ParticleFilter(M model, Index particles, std::uint64_t seed, double resample_fraction)
    : model_(std::move(model)), n_(particles), seed_(seed), resample_fraction_(resample_fraction) {
  PHM_CHECK(particles >= 1, "phm::prognostics::ParticleFilter", "particles must be >= 1, got ", particles);
  PHM_CHECK(resample_fraction >= 0 && resample_fraction <= 1, "phm::prognostics::ParticleFilter",
            "resample_fraction must be in [0, 1], got ", resample_fraction);
  initialize();
}

template <StateSpaceModel M>
void ParticleFilter<M>::initialize() {
  Rng rng(derive_seed(seed_, 0));
  particles_.resize(static_cast<std::size_t>(n_));
  for (auto& p : particles_) p = model_.sample_initial(rng);
  weights_.assign(static_cast<std::size_t>(n_), 1.0 / static_cast<double>(n_));
  steps_ = 0;
}

template <StateSpaceModel M>
void ParticleFilter<M>::update(double dt, double y) {
  ++steps_;
  Rng rng(derive_seed(seed_, steps_));
  std::vector<double> log_w(particles_.size());
  double max_log = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    particles_[i] = model_.propagate(particles_[i], dt, rng);
    log_w[i] = std::log(weights_[i]) + model_.log_likelihood(particles_[i], y);
    max_log = std::max(max_log, log_w[i]);
  }
  // Normalise in log space (the likelihoods of a surprising observation underflow otherwise);
  // if every particle has zero likelihood keep the previous weights rather than divide by zero.
  if (!std::isfinite(max_log)) return;
  double total = 0;
  for (std::size_t i = 0; i < particles_.size(); ++i) total += (weights_[i] = std::exp(log_w[i] - max_log));
  for (auto& w : weights_) w /= total;
  if (effective_sample_size() < resample_fraction_ * static_cast<double>(n_)) {
    const auto index = systematic_resample(weights_, uniform01(rng) / static_cast<double>(n_));
    std::vector<State> next(particles_.size());
    for (std::size_t i = 0; i < next.size(); ++i) next[i] = particles_[static_cast<std::size_t>(index[i])];
    particles_ = std::move(next);
    weights_.assign(particles_.size(), 1.0 / static_cast<double>(n_));
  }
}

template <StateSpaceModel M>
typename ParticleFilter<M>::State ParticleFilter<M>::mean() const {
  State m = State::Zero();
  for (std::size_t i = 0; i < particles_.size(); ++i) m += weights_[i] * particles_[i];
  return m;
}

template <StateSpaceModel M>
Eigen::Matrix<double, ParticleFilter<M>::State::RowsAtCompileTime, ParticleFilter<M>::State::RowsAtCompileTime>
ParticleFilter<M>::covariance() const {
  const State m = mean();
  Eigen::Matrix<double, State::RowsAtCompileTime, State::RowsAtCompileTime> c;
  c.setZero();
  for (std::size_t i = 0; i < particles_.size(); ++i) c += weights_[i] * (particles_[i] - m) * (particles_[i] - m).transpose();
  return c;
}

template <StateSpaceModel M>
double ParticleFilter<M>::effective_sample_size() const {
  double s = 0;
  for (const double w : weights_) s += w * w;
  return 1.0 / s;
}

template <StateSpaceModel M>
void ParticleFilter<M>::restore(std::vector<State> particles, std::vector<double> weights, std::uint64_t steps) {
  PHM_CHECK(particles.size() == static_cast<std::size_t>(n_) && weights.size() == particles.size(),
            "phm::prognostics::ParticleFilter::restore", "expected ", n_, " particles and weights, got ",
            particles.size(), " and ", weights.size());
  particles_ = std::move(particles);
  weights_ = std::move(weights);
  steps_ = steps;
}

}  // namespace phm::prognostics

#endif  // PHM_PROGNOSTICS_PARTICLE_FILTER_IMPL_HPP
