// phm::health multi-modality of the healthy set: BIC-chosen mixture and component separation.
#include <phm/health/multimodality.hpp>

#include <Eigen/Cholesky>

#include <algorithm>
#include <limits>

namespace phm::health {

HealthyClusters healthy_clusters(const Eigen::Ref<const Matrix>& healthy, const gmm::SelectOptions& options) {
  gmm::SelectionResult sel = gmm::select(healthy, options);
  HealthyClusters c;
  for (const auto& cand : sel.candidates)
    if (cand.ok && cand.covariance_type == sel.candidates[sel.best].covariance_type) {
      c.k.push_back(cand.n_components);
      c.bic.push_back(cand.bic);
    }
  c.mixture = std::move(sel.best_fit.model);
  c.n_components = c.mixture.n_components();
  const Index k = c.n_components;
  c.separation = Matrix::Zero(k, k);
  c.min_separation = std::numeric_limits<double>::infinity();
  for (Index a = 0; a < k; ++a)
    for (Index b = a + 1; b < k; ++b) {
      const Matrix avg = 0.5 * (c.mixture.covariance(a) + c.mixture.covariance(b));
      const Vector diff = (c.mixture.means().row(a) - c.mixture.means().row(b)).transpose();
      const double d2 = diff.dot(Eigen::LLT<Matrix>(avg).solve(diff));
      c.separation(a, b) = c.separation(b, a) = d2;
      c.min_separation = std::min(c.min_separation, d2);
    }
  return c;
}

Vector component_centre_d2(const features::MahalanobisModel& model, const gmm::GaussianMixture& mixture) {
  PHM_CHECK(mixture.n_features() == model.dimension(), "phm::health::component_centre_d2", "the mixture has ",
            mixture.n_features(), " features but the model has dimension ", model.dimension());
  return model.squared_distance(mixture.means());
}

}  // namespace phm::health
