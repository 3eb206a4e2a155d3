// phm::features Mahalanobis baseline: one Gaussian, D², χ² threshold, confidence ellipse.
#include <phm/features/mahalanobis.hpp>

#include <phm/features/chi_square.hpp>
#include <phm/io.hpp>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

namespace phm::features {

namespace {

/// Numerically positive definite: the factorization succeeded and every pivot L_ii² exceeds the
/// rounding level D·ε·max_j Σ_jj (a smaller pivot is noise of an exactly singular matrix).
bool factor_ok(const Eigen::LLT<Matrix>& llt, const Matrix& cov) {
  if (llt.info() != Eigen::Success) return false;
  const auto d = llt.matrixLLT().diagonal();
  if (!d.allFinite() || !(d.array() > 0.0).all()) return false;
  const double floor = static_cast<double>(cov.rows()) * std::numeric_limits<double>::epsilon() *
                       cov.diagonal().cwiseAbs().maxCoeff();
  return d.array().square().minCoeff() > floor;
}

void check_level(double level, const char* where) {
  PHM_CHECK(level > 0.0 && level < 1.0, where, "level must be in (0, 1), got ", level);
}

}  // namespace

MahalanobisModel::MahalanobisModel(Vector mean, Matrix covariance)
    : mean_(std::move(mean)), covariance_(std::move(covariance)) {
  constexpr const char* where = "phm::features::MahalanobisModel";
  PHM_CHECK(mean_.size() > 0, where, "mean must not be empty");
  PHM_CHECK(covariance_.rows() == mean_.size() && covariance_.cols() == mean_.size(), where, "covariance is ",
            covariance_.rows(), " x ", covariance_.cols(), " but mean has ", mean_.size(), " entries");
  check_all_finite(mean_, where, "mean");
  check_all_finite(covariance_.reshaped(), where, "covariance");
  const double asym = (covariance_ - covariance_.transpose()).cwiseAbs().maxCoeff();
  PHM_CHECK(asym <= 1e-10 * covariance_.cwiseAbs().maxCoeff(), where, "covariance is not symmetric (max |Σ − Σᵀ| = ",
            asym, ")");
  llt_.compute(covariance_);
  PHM_CHECK(factor_ok(llt_, covariance_), where, "covariance is not positive definite");
}

MahalanobisModel MahalanobisModel::fit(const Eigen::Ref<const Matrix>& X, const MahalanobisOptions& options) {
  constexpr const char* where = "phm::features::MahalanobisModel::fit";
  PHM_CHECK(X.cols() > 0, where, "X has no columns");
  PHM_CHECK(X.rows() > X.cols(), where, "X has ", X.rows(), " rows but a full covariance over ", X.cols(),
            " features needs more than ", X.cols());
  check_all_finite(X.reshaped(), where, "X");
  PHM_CHECK(std::isfinite(options.regularization) && options.regularization >= 0.0, where,
            "regularization must be finite and >= 0, got ", options.regularization);
  MahalanobisModel m;
  m.n_samples_ = X.rows();
  m.estimator_ = options.estimator;
  m.mean_ = X.colwise().mean().transpose();
  const Matrix centered = X.rowwise() - m.mean_.transpose();
  const double denom = options.estimator == CovarianceEstimator::unbiased ? static_cast<double>(X.rows() - 1)
                                                                           : static_cast<double>(X.rows());
  const Matrix raw = (centered.transpose() * centered) / denom;
  const double scale = raw.trace() / static_cast<double>(raw.rows());
  double lambda = options.regularization;
  for (int attempt = 0; attempt <= 30; ++attempt) {
    m.covariance_ = raw;
    m.covariance_.diagonal().array() += lambda;
    m.llt_.compute(m.covariance_);
    if (factor_ok(m.llt_, m.covariance_)) {
      m.regularization_ = lambda;
      m.regularization_raised_ = attempt > 0;
      return m;
    }
    lambda = std::max(10.0 * lambda, 1e-12 * (scale > 0.0 ? scale : 1.0));
  }
  detail::raise<invalid_argument>(where, ": the covariance could not be made positive definite (regularization up to ",
                                  lambda, ")");
}

void MahalanobisModel::check_fitted(const char* where) const {
  PHM_CHECK(fitted(), where, "the model has not been fitted");
}

double MahalanobisModel::log_determinant() const {
  check_fitted("phm::features::MahalanobisModel::log_determinant");
  return 2.0 * llt_.matrixLLT().diagonal().array().log().sum();
}

Vector MahalanobisModel::squared_distance(const Eigen::Ref<const Matrix>& X) const {
  constexpr const char* where = "phm::features::MahalanobisModel::squared_distance";
  check_fitted(where);
  PHM_CHECK(X.cols() == dimension(), where, "X has ", X.cols(), " columns but the model has dimension ", dimension());
  check_all_finite(X.reshaped(), where, "X");
  // Y = L⁻¹ (X − μ)ᵀ column by column (D × N), then D² = squared column norms.
  Matrix y = (X.rowwise() - mean_.transpose()).transpose();
  llt_.matrixL().solveInPlace(y);
  return y.colwise().squaredNorm().transpose();
}

Vector MahalanobisModel::negative_log_likelihood(const Eigen::Ref<const Matrix>& X) const {
  const Vector d2 = squared_distance(X);
  const double log_norm = 0.5 * (static_cast<double>(dimension()) * std::log(2.0 * std::numbers::pi) + log_determinant());
  return (0.5 * d2.array() + log_norm).matrix();
}

double MahalanobisModel::threshold(double level, ThresholdRule rule) const {
  constexpr const char* where = "phm::features::MahalanobisModel::threshold";
  check_fitted(where);
  check_level(level, where);
  const auto d = static_cast<double>(dimension());
  if (rule == ThresholdRule::chi_square) return chi_square_quantile(level, d);
  PHM_CHECK(rule == ThresholdRule::hotelling_new || rule == ThresholdRule::hotelling_fitted, where,
            "unknown threshold rule ", static_cast<int>(rule));
  PHM_CHECK(n_samples_ > dimension() + 1, where, "Hotelling thresholds need the fit's sample count n > D + 1 = ",
            dimension() + 1, ", got n = ", n_samples_, n_samples_ == 0 ? " (model built from parameters)" : "");
  const auto n = static_cast<double>(n_samples_);
  // Thresholds for D² under the unbiased S, then rescaled to this model's covariance estimate.
  const double t_unbiased = rule == ThresholdRule::hotelling_new
                                ? d * (n + 1.0) * (n - 1.0) / (n * (n - d)) * f_quantile(level, d, n - d)
                                : (n - 1.0) * (n - 1.0) / n * beta_quantile(level, d / 2.0, (n - d - 1.0) / 2.0);
  return estimator_ == CovarianceEstimator::maximum_likelihood ? t_unbiased * n / (n - 1.0) : t_unbiased;
}

Matrix MahalanobisModel::sub_covariance(Index i, Index j, const char* where) const {
  check_fitted(where);
  PHM_CHECK(i >= 0 && i < dimension() && j >= 0 && j < dimension() && i != j, where,
            "coordinates (i, j) must be two different indices in [0, ", dimension(), "), got (", i, ", ", j, ")");
  Matrix s(2, 2);
  s << covariance_(i, i), covariance_(i, j), covariance_(j, i), covariance_(j, j);
  return s;
}

Matrix MahalanobisModel::ellipse(double level, Index n_points, Index i, Index j) const {
  constexpr const char* where = "phm::features::MahalanobisModel::ellipse";
  check_level(level, where);
  PHM_CHECK(n_points >= 3, where, "n_points must be >= 3, got ", n_points);
  const Matrix s = sub_covariance(i, j, where);
  const Matrix l = Eigen::LLT<Matrix>(s).matrixL();
  const double r = std::sqrt(chi_square_quantile(level, 2.0));
  Matrix pts(n_points, 2);
  for (Index k = 0; k < n_points; ++k) {
    // x = μ + r L (cos θ, sin θ)ᵀ satisfies (x − μ)ᵀ Σ⁻¹ (x − μ) = r² exactly; the last point equals the first.
    const double theta = 2.0 * std::numbers::pi * static_cast<double>(k % (n_points - 1)) /
                         static_cast<double>(n_points - 1);
    Eigen::Vector2d u(std::cos(theta), std::sin(theta));
    const Eigen::Vector2d p = r * (l * u);
    pts(k, 0) = mean_[i] + p[0];
    pts(k, 1) = mean_[j] + p[1];
  }
  return pts;
}

EllipseAxes MahalanobisModel::ellipse_axes(double level, Index i, Index j) const {
  constexpr const char* where = "phm::features::MahalanobisModel::ellipse_axes";
  check_level(level, where);
  const Matrix s = sub_covariance(i, j, where);
  const Eigen::SelfAdjointEigenSolver<Matrix> eig(s);  // ascending eigenvalues
  const double q = chi_square_quantile(level, 2.0);
  EllipseAxes a;
  a.center = Vector(2);
  a.center << mean_[i], mean_[j];
  a.semi_axes = Vector(2);
  a.semi_axes << std::sqrt(q * eig.eigenvalues()[1]), std::sqrt(q * eig.eigenvalues()[0]);
  const auto major = eig.eigenvectors().col(1);
  double angle = std::atan2(major[1], major[0]);
  if (angle <= -std::numbers::pi / 2) angle += std::numbers::pi;
  if (angle > std::numbers::pi / 2) angle -= std::numbers::pi;
  a.angle = angle;
  return a;
}

nlohmann::json MahalanobisModel::to_json() const {
  check_fitted("phm::features::MahalanobisModel::to_json");
  nlohmann::json rows = nlohmann::json::array();
  for (Index r = 0; r < covariance_.rows(); ++r)
    rows.push_back(std::vector<double>(covariance_.row(r).begin(), covariance_.row(r).end()));
  return {{"format", "phm.mahalanobis"},
          {"version", 1},
          {"mean", std::vector<double>(mean_.data(), mean_.data() + mean_.size())},
          {"covariance", rows},
          {"regularization", regularization_},
          {"n_samples", n_samples_},
          {"estimator", estimator_ == CovarianceEstimator::unbiased ? "unbiased" : "maximum_likelihood"}};
}

MahalanobisModel MahalanobisModel::from_json(const nlohmann::json& j) {
  constexpr const char* where = "phm::features::MahalanobisModel::from_json";
  (void)io::check_format(j, "phm.mahalanobis", 1, where);
  std::vector<double> mean;
  std::vector<std::vector<double>> rows;
  double reg = 0.0;
  Index n = 0;
  std::string estimator;
  try {
    mean = j.at("mean").get<std::vector<double>>();
    rows = j.at("covariance").get<std::vector<std::vector<double>>>();
    reg = j.value("regularization", 0.0);
    n = j.value("n_samples", Index{0});
    estimator = j.value("estimator", std::string("maximum_likelihood"));
  } catch (const nlohmann::json::exception& e) {
    detail::raise<invalid_argument>(where, ": malformed Mahalanobis document: ", e.what());
  }
  const auto d = static_cast<Index>(mean.size());
  PHM_CHECK(static_cast<Index>(rows.size()) == d, where, "covariance has ", rows.size(), " rows but mean has ", d,
            " entries");
  Matrix cov(d, d);
  for (Index r = 0; r < d; ++r) {
    const auto& row = rows[static_cast<std::size_t>(r)];
    PHM_CHECK(static_cast<Index>(row.size()) == d, where, "covariance row ", r, " has ", row.size(), " entries, not ", d);
    for (Index c = 0; c < d; ++c) cov(r, c) = row[static_cast<std::size_t>(c)];
  }
  MahalanobisModel m(Eigen::Map<const Vector>(mean.data(), d), std::move(cov));
  m.regularization_ = reg;
  PHM_CHECK(estimator == "maximum_likelihood" || estimator == "unbiased", where,
            "estimator must be \"maximum_likelihood\" or \"unbiased\", got \"", estimator, "\"");
  PHM_CHECK(n >= 0, where, "n_samples must be >= 0, got ", n);
  m.n_samples_ = n;
  m.estimator_ = estimator == "unbiased" ? CovarianceEstimator::unbiased : CovarianceEstimator::maximum_likelihood;
  return m;
}

}  // namespace phm::features
