// phm::features PCA by thin SVD with deterministic signs.
#include <phm/features/pca.hpp>

#include <phm/io.hpp>

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <vector>

namespace phm::features {

namespace {

std::vector<double> to_vector(const Vector& v) { return {v.data(), v.data() + v.size()}; }

Vector from_vector(const std::vector<double>& v) {
  return Eigen::Map<const Vector>(v.data(), static_cast<Index>(v.size()));
}

/// Index of the entry of largest magnitude, the first on a tie (numpy.argmax semantics).
template <class V>
Index argmax_abs(const V& v) {
  Index best = 0;
  for (Index i = 1; i < v.size(); ++i)
    if (std::abs(v[i]) > std::abs(v[best])) best = i;
  return best;
}

}  // namespace

Pca Pca::fit(const Eigen::Ref<const Matrix>& X, const PcaOptions& options) {
  constexpr const char* where = "phm::features::Pca::fit";
  PHM_CHECK(X.rows() >= 2 && X.cols() >= 1, where, "X must have at least 2 rows and 1 column, got ", X.rows(), " x ",
            X.cols());
  check_all_finite(X.reshaped(), where, "X");
  const Index max_k = std::min(X.rows(), X.cols());
  PHM_CHECK(options.components >= 0 && options.components <= max_k, where, "components must be in [0, min(N, D) = ",
            max_k, "], got ", options.components);
  const Index k = options.components == 0 ? max_k : options.components;

  Pca p;
  p.n_samples_ = X.rows();
  p.mean_ = X.colwise().mean().transpose();
  const Matrix centered = X.rowwise() - p.mean_.transpose();
  const bool need_u = options.sign_rule == SignRule::largest_score_positive;
  Eigen::BDCSVD<Matrix> svd(centered, need_u ? (Eigen::ComputeThinU | Eigen::ComputeThinV) : Eigen::ComputeThinV);
  const Vector& s = svd.singularValues();
  Matrix v = svd.matrixV();  // D × min(N, D), columns are the axes
  Matrix u;
  if (need_u) u = svd.matrixU();
  for (Index c = 0; c < v.cols(); ++c) {
    const double sign = need_u ? (u.col(c)[argmax_abs(u.col(c))] < 0.0 ? -1.0 : 1.0)
                               : (v.col(c)[argmax_abs(v.col(c))] < 0.0 ? -1.0 : 1.0);
    v.col(c) *= sign;
  }
  const double total = s.squaredNorm();
  const double n1 = static_cast<double>(X.rows() - 1);
  p.components_ = v.leftCols(k).transpose();
  p.singular_values_ = s.head(k);
  p.explained_variance_ = s.head(k).array().square() / n1;
  p.explained_variance_ratio_ =
      total > 0.0 ? Vector(s.head(k).array().square() / total) : Vector(Vector::Zero(k));
  return p;
}

Matrix Pca::transform(const Eigen::Ref<const Matrix>& X) const {
  constexpr const char* where = "phm::features::Pca::transform";
  PHM_CHECK(fitted(), where, "the PCA has not been fitted");
  PHM_CHECK(X.cols() == dimension(), where, "X has ", X.cols(), " columns but the PCA was fitted on ", dimension());
  return (X.rowwise() - mean_.transpose()) * components_.transpose();
}

Matrix Pca::inverse_transform(const Eigen::Ref<const Matrix>& Z) const {
  constexpr const char* where = "phm::features::Pca::inverse_transform";
  PHM_CHECK(fitted(), where, "the PCA has not been fitted");
  PHM_CHECK(Z.cols() == n_components(), where, "Z has ", Z.cols(), " columns but the PCA has ", n_components(),
            " components");
  return (Z * components_).rowwise() + mean_.transpose();
}

nlohmann::json Pca::to_json() const {
  nlohmann::json rows = nlohmann::json::array();
  for (Index r = 0; r < components_.rows(); ++r) rows.push_back(to_vector(components_.row(r).transpose()));
  return {{"format", "phm.pca"},
          {"version", 1},
          {"mean_", to_vector(mean_)},
          {"components_", rows},
          {"singular_values_", to_vector(singular_values_)},
          {"explained_variance_", to_vector(explained_variance_)},
          {"explained_variance_ratio_", to_vector(explained_variance_ratio_)},
          {"n_samples_", n_samples_}};
}

Pca Pca::from_json(const nlohmann::json& j) {
  constexpr const char* where = "phm::features::Pca::from_json";
  (void)io::check_format(j, "phm.pca", 1, where);
  Pca p;
  try {
    p.mean_ = from_vector(j.at("mean_").get<std::vector<double>>());
    const auto rows = j.at("components_").get<std::vector<std::vector<double>>>();
    p.components_.resize(static_cast<Index>(rows.size()), p.mean_.size());
    for (std::size_t r = 0; r < rows.size(); ++r) {
      PHM_CHECK(static_cast<Index>(rows[r].size()) == p.mean_.size(), where, "components_[", r, "] has ",
                rows[r].size(), " entries but mean_ has ", p.mean_.size());
      p.components_.row(static_cast<Index>(r)) = from_vector(rows[r]).transpose();
    }
    p.singular_values_ = from_vector(j.at("singular_values_").get<std::vector<double>>());
    p.explained_variance_ = from_vector(j.at("explained_variance_").get<std::vector<double>>());
    p.explained_variance_ratio_ = from_vector(j.at("explained_variance_ratio_").get<std::vector<double>>());
    p.n_samples_ = j.at("n_samples_").get<Index>();
  } catch (const nlohmann::json::exception& e) {
    detail::raise<invalid_argument>(where, ": malformed PCA document: ", e.what());
  }
  const Index k = p.components_.rows();
  PHM_CHECK(p.mean_.size() > 0 && k > 0, where, "mean_ and components_ must not be empty");
  PHM_CHECK(p.singular_values_.size() == k && p.explained_variance_.size() == k &&
                p.explained_variance_ratio_.size() == k,
            where, "singular_values_, explained_variance_ and explained_variance_ratio_ need ", k, " entries");
  check_all_finite(p.mean_, where, "mean_");
  check_all_finite(p.components_.reshaped(), where, "components_");
  return p;
}

}  // namespace phm::features
