// phm::gmm::GaussianMixture: parameters, factors, scoring, sampling, JSON.
#include <phm/gmm/gaussian_mixture.hpp>

#include <phm/io.hpp>

#include "detail/kernel.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

namespace phm::gmm {

namespace {

constexpr double log_2pi = 1.8378770664093454835606594728112;  // ln(2π)

[[nodiscard]] Index expected_covariance_blocks(CovarianceType type, Index K) noexcept {
  return type == CovarianceType::full ? K : 1;
}

/// Upper-triangular U = L⁻ᵀ of Σ = L Lᵀ; false when Σ is not numerically positive definite.
[[nodiscard]] bool precision_factor(const Matrix& cov, Matrix& U) {
  const Index d = cov.rows();
  Eigen::LLT<Matrix> llt(cov);
  if (llt.info() != Eigen::Success) return false;
  const Matrix L = llt.matrixL();
  for (Index j = 0; j < d; ++j)
    if (!(L(j, j) > 0.0) || !std::isfinite(L(j, j))) return false;
  const Matrix Linv = L.triangularView<Eigen::Lower>().solve(Matrix::Identity(d, d));
  U = Linv.transpose();
  return U.allFinite();
}

}  // namespace

std::string_view to_string(CovarianceType type) noexcept {
  switch (type) {
    case CovarianceType::full: return "full";
    case CovarianceType::tied: return "tied";
    case CovarianceType::diag: return "diag";
    case CovarianceType::spherical: return "spherical";
  }
  return "full";
}

CovarianceType parse_covariance_type(std::string_view name) {
  if (name == "full") return CovarianceType::full;
  if (name == "tied") return CovarianceType::tied;
  if (name == "diag") return CovarianceType::diag;
  if (name == "spherical") return CovarianceType::spherical;
  phm::detail::raise<invalid_argument>("phm::gmm::parse_covariance_type: unknown covariance type \"", name,
                                  "\" (expected full, tied, diag or spherical)");
}

Index n_parameters(CovarianceType type, Index K, Index d) noexcept {
  Index cov = 0;
  switch (type) {
    case CovarianceType::full: cov = K * d * (d + 1) / 2; break;
    case CovarianceType::tied: cov = d * (d + 1) / 2; break;
    case CovarianceType::diag: cov = K * d; break;
    case CovarianceType::spherical: cov = K; break;
  }
  return cov + K * d + K - 1;
}

GaussianMixture::GaussianMixture(CovarianceType type, Vector weights, Matrix means, std::vector<Matrix> covariances)
    : type_(type), weights_(std::move(weights)), means_(std::move(means)), covariances_(std::move(covariances)) {
  constexpr const char* where = "phm::gmm::GaussianMixture";
  const Index K = weights_.size(), d = means_.cols();
  PHM_CHECK(K >= 1, where, "weights must not be empty");
  PHM_CHECK(means_.rows() == K && d >= 1, where, "means must be K x d = ", K, " x d (d >= 1), got ", means_.rows(),
            " x ", d);
  check_all_finite(weights_, where, "weights");
  check_all_finite(means_.reshaped(), where, "means");
  for (Index k = 0; k < K; ++k) PHM_CHECK(weights_[k] > 0.0, where, "weights[", k, "] must be positive, got ", weights_[k]);
  PHM_CHECK(std::abs(weights_.sum() - 1.0) <= 1e-8, where, "weights must sum to 1, got ", weights_.sum());
  const auto blocks = static_cast<std::size_t>(expected_covariance_blocks(type_, K));
  PHM_CHECK(covariances_.size() == blocks, where, "covariance_type ", to_string(type_), " needs ", blocks,
            " covariance block(s), got ", covariances_.size());
  for (std::size_t b = 0; b < covariances_.size(); ++b) {
    const Matrix& C = covariances_[b];
    check_all_finite(C.reshaped(), where, "covariances");
    switch (type_) {
      case CovarianceType::full:
      case CovarianceType::tied:
        PHM_CHECK(C.rows() == d && C.cols() == d, where, "covariance ", b, " must be ", d, " x ", d, ", got ", C.rows(),
                  " x ", C.cols());
        PHM_CHECK((C - C.transpose()).cwiseAbs().maxCoeff() <= 1e-10 * std::max(1e-300, C.cwiseAbs().maxCoeff()),
                  where, "covariance ", b, " is not symmetric");
        break;
      case CovarianceType::diag:
        PHM_CHECK(C.rows() == K && C.cols() == d, where, "diag covariances must be K x d = ", K, " x ", d, ", got ",
                  C.rows(), " x ", C.cols());
        break;
      case CovarianceType::spherical:
        PHM_CHECK(C.rows() == K && C.cols() == 1, where, "spherical covariances must be K x 1 = ", K,
                  " x 1, got ", C.rows(), " x ", C.cols());
        break;
    }
  }
  factor(where);
}

Index GaussianMixture::try_factor() {
  const Index K = n_components(), d = n_features();
  prec_chol_.clear();
  inv_sd_.resize(0, 0);
  log_const_.resize(K);
  Vector half_log_det_prec = Vector::Zero(K);  // Σ log U_jj = −½ log|Σ_k|
  if (type_ == CovarianceType::full || type_ == CovarianceType::tied) {
    prec_chol_.resize(covariances_.size());
    for (std::size_t b = 0; b < covariances_.size(); ++b)
      if (!precision_factor(covariances_[b], prec_chol_[b])) return static_cast<Index>(b);
    for (Index k = 0; k < K; ++k) {
      const Matrix& U = prec_chol_[type_ == CovarianceType::tied ? 0 : static_cast<std::size_t>(k)];
      half_log_det_prec[k] = U.diagonal().array().log().sum();
    }
  } else {
    inv_sd_.resize(K, d);
    const Matrix& C = covariances_[0];
    for (Index k = 0; k < K; ++k) {
      for (Index j = 0; j < d; ++j) {
        const double v = type_ == CovarianceType::diag ? C(k, j) : C(k, 0);
        if (!(v > 0.0) || !std::isfinite(v)) return k;
        inv_sd_(k, j) = 1.0 / std::sqrt(v);
      }
      half_log_det_prec[k] = inv_sd_.row(k).array().log().sum();
    }
  }
  for (Index k = 0; k < K; ++k)
    log_const_[k] = std::log(weights_[k]) - 0.5 * static_cast<double>(d) * log_2pi + half_log_det_prec[k];
  return -1;
}

void GaussianMixture::factor(const char* where) {
  const Index bad = try_factor();
  if (bad >= 0)
    phm::detail::raise<invalid_argument>(
        where, ": the covariance of component ", bad, " is not positive definite (",
        (type_ == CovarianceType::tied ? "the shared covariance" : "an ill-defined covariance"),
        ", e.g. collapsed or singleton samples); increase reg_covar, reduce n_components or scale the data");
}

Index GaussianMixture::assign_factored(CovarianceType type, Vector weights, Matrix means, std::vector<Matrix> covariances) {
  type_ = type;
  weights_ = std::move(weights);
  means_ = std::move(means);
  covariances_ = std::move(covariances);
  return try_factor();
}

GaussianMixture GaussianMixture::from_precisions(CovarianceType type, Vector weights, Matrix means,
                                                 const std::vector<Matrix>& precisions) {
  constexpr const char* where = "phm::gmm::GaussianMixture::from_precisions";
  std::vector<Matrix> cov;
  cov.reserve(precisions.size());
  for (std::size_t b = 0; b < precisions.size(); ++b) {
    const Matrix& P = precisions[b];
    check_all_finite(P.reshaped(), where, "precisions");
    if (type == CovarianceType::full || type == CovarianceType::tied) {
      PHM_CHECK(P.rows() == P.cols(), where, "precision ", b, " must be square, got ", P.rows(), " x ", P.cols());
      Eigen::LLT<Matrix> llt(P);
      PHM_CHECK(llt.info() == Eigen::Success, where, "precision ", b, " is not positive definite");
      Matrix C = llt.solve(Matrix::Identity(P.rows(), P.cols()));
      cov.push_back(0.5 * (C + C.transpose()));
    } else {
      PHM_CHECK((P.array() > 0.0).all(), where, "precisions must be positive");
      cov.push_back(P.cwiseInverse());
    }
  }
  return GaussianMixture(type, std::move(weights), std::move(means), std::move(cov));
}

Matrix GaussianMixture::covariance(Index k) const {
  PHM_CHECK(k >= 0 && k < n_components(), "phm::gmm::GaussianMixture::covariance", "component ", k,
            " out of range [0, ", n_components(), ")");
  const Index d = n_features();
  switch (type_) {
    case CovarianceType::full: return covariances_[static_cast<std::size_t>(k)];
    case CovarianceType::tied: return covariances_[0];
    case CovarianceType::diag: return covariances_[0].row(k).transpose().asDiagonal();
    case CovarianceType::spherical: return covariances_[0](k, 0) * Matrix::Identity(d, d);
  }
  return {};
}

std::vector<Matrix> GaussianMixture::precisions() const {
  std::vector<Matrix> out;
  if (type_ == CovarianceType::full || type_ == CovarianceType::tied) {
    for (const Matrix& U : prec_chol_) out.push_back(U * U.transpose());
  } else {
    out.push_back(covariances_[0].cwiseInverse());
  }
  return out;
}

std::vector<Matrix> GaussianMixture::precisions_cholesky() const {
  if (type_ == CovarianceType::full || type_ == CovarianceType::tied) return prec_chol_;
  return {covariances_[0].cwiseSqrt().cwiseInverse()};
}

namespace {

void check_input(const GaussianMixture& m, const Eigen::Ref<const Matrix>& X, const char* where) {
  PHM_CHECK(!m.empty(), where, "the mixture has no components (default-constructed)");
  PHM_CHECK(X.rows() > 0, where, "X must have at least one row");
  PHM_CHECK(X.cols() == m.n_features(), where, "X has ", X.cols(), " columns but the mixture has ", m.n_features(),
            " features");
  // The vectorised test first; the element-wise one only to name the first offending entry.
  if (!detail::all_finite(X)) check_all_finite(X.reshaped(), where, "X");
}

}  // namespace

Vector GaussianMixture::score_samples(const Eigen::Ref<const Matrix>& X, unsigned threads) const {
  check_input(*this, X, "phm::gmm::GaussianMixture::score_samples");
  const Index N = X.rows(), K = n_components();
  Vector out(N);
  const Index blocks = detail::n_blocks(N);
  const unsigned t = N * K * n_features() * n_features() < 4'000'000 ? 1u : detail::resolve_threads(threads);
  const Index workers = detail::n_workers(blocks, t);
  std::vector<detail::BlockScratch> scratch(static_cast<std::size_t>(workers));
  std::vector<std::vector<double>> lp(static_cast<std::size_t>(workers));
  for (Index w = 0; w < workers; ++w) {
    scratch[static_cast<std::size_t>(w)].ensure(n_features());
    lp[static_cast<std::size_t>(w)].resize(static_cast<std::size_t>(detail::block_rows * K));
  }
  detail::parallel_blocks(blocks, t, [&](Index w, Index b) {
    const Index start = b * detail::block_rows, B = std::min(detail::block_rows, N - start);
    double* buf = lp[static_cast<std::size_t>(w)].data();
    detail::block_log_prob(*this, X.data(), X.outerStride(), start, B, scratch[static_cast<std::size_t>(w)], buf);
    detail::block_log_sum_exp(buf, B, K, out.data() + start, nullptr);
  });
  return out;
}

double GaussianMixture::score(const Eigen::Ref<const Matrix>& X, unsigned threads) const {
  return score_samples(X, threads).mean();
}

Matrix GaussianMixture::weighted_log_prob(const Eigen::Ref<const Matrix>& X) const {
  check_input(*this, X, "phm::gmm::GaussianMixture::weighted_log_prob");
  const Index N = X.rows(), K = n_components();
  Matrix out(N, K);
  detail::BlockScratch s;
  s.ensure(n_features());
  Matrix lp(detail::block_rows, K);
  for (Index b = 0; b < detail::n_blocks(N); ++b) {
    const Index start = b * detail::block_rows, B = std::min(detail::block_rows, N - start);
    detail::block_log_prob(*this, X.data(), X.outerStride(), start, B, s, lp.data());
    out.middleRows(start, B) = Eigen::Map<const Matrix>(lp.data(), B, K);
  }
  return out;
}

Matrix GaussianMixture::predict_proba(const Eigen::Ref<const Matrix>& X) const {
  check_input(*this, X, "phm::gmm::GaussianMixture::predict_proba");
  const Index N = X.rows(), K = n_components();
  Matrix out(N, K);
  detail::BlockScratch s;
  s.ensure(n_features());
  std::vector<double> lp(static_cast<std::size_t>(detail::block_rows * K)), resp(lp.size()),
      lse(static_cast<std::size_t>(detail::block_rows));
  for (Index b = 0; b < detail::n_blocks(N); ++b) {
    const Index start = b * detail::block_rows, B = std::min(detail::block_rows, N - start);
    detail::block_log_prob(*this, X.data(), X.outerStride(), start, B, s, lp.data());
    detail::block_log_sum_exp(lp.data(), B, K, lse.data(), resp.data());
    for (Index k = 0; k < K; ++k)
      for (Index i = 0; i < B; ++i) out(start + i, k) = resp[static_cast<std::size_t>(i + k * B)];
  }
  return out;
}

std::vector<Index> GaussianMixture::predict(const Eigen::Ref<const Matrix>& X) const {
  check_input(*this, X, "phm::gmm::GaussianMixture::predict");
  const Matrix lp = weighted_log_prob(X);
  std::vector<Index> labels(static_cast<std::size_t>(X.rows()));
  for (Index n = 0; n < X.rows(); ++n) lp.row(n).maxCoeff(&labels[static_cast<std::size_t>(n)]);
  return labels;
}

Matrix GaussianMixture::mahalanobis_squared(const Eigen::Ref<const Matrix>& X) const {
  check_input(*this, X, "phm::gmm::GaussianMixture::mahalanobis_squared");
  const Index N = X.rows(), K = n_components();
  Matrix out(N, K);
  detail::BlockScratch s;
  s.ensure(n_features());
  Matrix q(detail::block_rows, K);
  for (Index b = 0; b < detail::n_blocks(N); ++b) {
    const Index start = b * detail::block_rows, B = std::min(detail::block_rows, N - start);
    detail::block_log_prob(*this, X.data(), X.outerStride(), start, B, s, q.data(), true);
    out.middleRows(start, B) = Eigen::Map<const Matrix>(q.data(), B, K);
  }
  return out;
}

Sample GaussianMixture::sample(Index n, std::uint64_t seed) const {
  constexpr const char* where = "phm::gmm::GaussianMixture::sample";
  PHM_CHECK(!empty(), where, "the mixture has no components");
  PHM_CHECK(n >= 1, where, "n must be at least 1, got ", n);
  const Index K = n_components(), d = n_features();
  Rng rng(seed);
  // Component counts: one categorical draw per sample (inverse CDF of the weights).
  std::vector<Index> counts(static_cast<std::size_t>(K), 0);
  for (Index i = 0; i < n; ++i) {
    const double u = uniform01(rng);
    double acc = 0.0;
    Index k = 0;
    for (; k < K - 1; ++k) {
      acc += weights_[k];
      if (u < acc) break;
    }
    ++counts[static_cast<std::size_t>(k)];
  }
  Sample out;
  out.X.resize(n, d);
  out.labels.reserve(static_cast<std::size_t>(n));
  Index row = 0;
  Vector z(d);
  for (Index k = 0; k < K; ++k) {
    const Matrix L = covariance(k).llt().matrixL();
    for (Index c = 0; c < counts[static_cast<std::size_t>(k)]; ++c, ++row) {
      for (Index j = 0; j < d; ++j) z[j] = standard_normal(rng);
      out.X.row(row) = means_.row(k) + (L.triangularView<Eigen::Lower>() * z).transpose();
      out.labels.push_back(k);
    }
  }
  return out;
}

double GaussianMixture::bic(const Eigen::Ref<const Matrix>& X) const {
  const auto N = static_cast<double>(X.rows());
  return -2.0 * score(X) * N + static_cast<double>(n_parameters()) * std::log(N);
}

double GaussianMixture::aic(const Eigen::Ref<const Matrix>& X) const {
  const auto N = static_cast<double>(X.rows());
  return -2.0 * score(X) * N + 2.0 * static_cast<double>(n_parameters());
}

// ---- JSON -----------------------------------------------------------------------------

namespace {

using nlohmann::json;

[[nodiscard]] json matrix_json(const Matrix& M) {
  json rows = json::array();
  for (Index i = 0; i < M.rows(); ++i) {
    json r = json::array();
    for (Index j = 0; j < M.cols(); ++j) r.push_back(M(i, j));
    rows.push_back(std::move(r));
  }
  return rows;
}

[[nodiscard]] json vector_json(const Vector& v) {
  json r = json::array();
  for (Index i = 0; i < v.size(); ++i) r.push_back(v[i]);
  return r;
}

/// Covariance-like blocks (covariances_, precisions_, precisions_cholesky_) in scikit-learn layout.
[[nodiscard]] json blocks_json(CovarianceType type, const std::vector<Matrix>& blocks) {
  switch (type) {
    case CovarianceType::full: {
      json a = json::array();
      for (const Matrix& M : blocks) a.push_back(matrix_json(M));
      return a;
    }
    case CovarianceType::tied:
    case CovarianceType::diag: return matrix_json(blocks[0]);
    case CovarianceType::spherical: return vector_json(blocks[0].col(0));
  }
  return {};
}

[[nodiscard]] Matrix parse_matrix(const json& j, const char* where, const char* name) {
  PHM_CHECK(j.is_array() && !j.empty() && j[0].is_array(), where, name, " must be a non-empty array of rows");
  const auto rows = static_cast<Index>(j.size()), cols = static_cast<Index>(j[0].size());
  Matrix M(rows, cols);
  for (Index i = 0; i < rows; ++i) {
    const json& r = j[static_cast<std::size_t>(i)];
    PHM_CHECK(r.is_array() && static_cast<Index>(r.size()) == cols, where, name, ": row ", i, " has ",
              (r.is_array() ? r.size() : 0), " entries, expected ", cols);
    for (Index c = 0; c < cols; ++c) {
      const json& v = r[static_cast<std::size_t>(c)];
      PHM_CHECK(v.is_number(), where, name, "[", i, "][", c, "] is not a number");
      M(i, c) = v.get<double>();
    }
  }
  return M;
}

[[nodiscard]] Vector parse_vector(const json& j, const char* where, const char* name) {
  PHM_CHECK(j.is_array() && !j.empty(), where, name, " must be a non-empty array");
  Vector v(static_cast<Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    PHM_CHECK(j[i].is_number(), where, name, "[", i, "] is not a number");
    v[static_cast<Index>(i)] = j[i].get<double>();
  }
  return v;
}

[[nodiscard]] std::vector<Matrix> parse_blocks(CovarianceType type, const json& j, const char* where,
                                               const char* name) {
  switch (type) {
    case CovarianceType::full: {
      PHM_CHECK(j.is_array() && !j.empty(), where, name, " must be an array of K matrices");
      std::vector<Matrix> out;
      for (const json& m : j) out.push_back(parse_matrix(m, where, name));
      return out;
    }
    case CovarianceType::tied:
    case CovarianceType::diag: return {parse_matrix(j, where, name)};
    case CovarianceType::spherical: return {Matrix(parse_vector(j, where, name))};
  }
  return {};
}

}  // namespace

nlohmann::json GaussianMixture::to_json() const {
  PHM_CHECK(!empty(), "phm::gmm::GaussianMixture::to_json", "the mixture has no components");
  json doc;
  doc["format"] = "phm.gmm";
  doc["version"] = 1;
  doc["covariance_type"] = std::string(to_string(type_));
  doc["n_components"] = n_components();
  doc["n_features_in_"] = n_features();
  doc["weights_"] = vector_json(weights_);
  doc["means_"] = matrix_json(means_);
  doc["covariances_"] = blocks_json(type_, covariances_);
  doc["precisions_cholesky_"] = blocks_json(type_, precisions_cholesky());
  return doc;
}

GaussianMixture GaussianMixture::from_json(const nlohmann::json& doc) {
  constexpr const char* where = "phm::gmm::GaussianMixture::from_json";
  PHM_CHECK(doc.is_object(), where, "expected a JSON object");
  if (doc.contains("format")) (void)io::check_format(doc, "phm.gmm", 1, where);
  for (const char* key : {"covariance_type", "weights_", "means_"})
    PHM_CHECK(doc.contains(key), where, "missing \"", key, "\"");
  PHM_CHECK(doc["covariance_type"].is_string(), where, "\"covariance_type\" must be a string");
  const CovarianceType type = parse_covariance_type(doc["covariance_type"].get<std::string>());
  Vector w = parse_vector(doc["weights_"], where, "weights_");
  Matrix means = parse_matrix(doc["means_"], where, "means_");
  if (doc.contains("covariances_"))
    return GaussianMixture(type, std::move(w), std::move(means), parse_blocks(type, doc["covariances_"], where, "covariances_"));
  if (doc.contains("precisions_"))
    return from_precisions(type, std::move(w), std::move(means), parse_blocks(type, doc["precisions_"], where, "precisions_"));
  PHM_CHECK(doc.contains("precisions_cholesky_"), where,
            "needs one of \"covariances_\", \"precisions_\" or \"precisions_cholesky_\"");
  std::vector<Matrix> pc = parse_blocks(type, doc["precisions_cholesky_"], where, "precisions_cholesky_");
  std::vector<Matrix> prec;
  for (const Matrix& U : pc) {
    if (type == CovarianceType::full || type == CovarianceType::tied) {
      PHM_CHECK(U.rows() == U.cols(), where, "precisions_cholesky_ blocks must be square");
      const Matrix Ut = U.triangularView<Eigen::Upper>();
      prec.push_back(Ut * Ut.transpose());
    } else {
      prec.push_back(U.cwiseProduct(U));
    }
  }
  return from_precisions(type, std::move(w), std::move(means), prec);
}

bool operator==(const GaussianMixture& a, const GaussianMixture& b) {
  if (a.type_ != b.type_ || a.weights_.size() != b.weights_.size() || a.means_.rows() != b.means_.rows() ||
      a.means_.cols() != b.means_.cols() || a.covariances_.size() != b.covariances_.size())
    return false;
  if (a.weights_ != b.weights_ || a.means_ != b.means_) return false;
  for (std::size_t i = 0; i < a.covariances_.size(); ++i)
    if (a.covariances_[i].rows() != b.covariances_[i].rows() || a.covariances_[i].cols() != b.covariances_[i].cols() ||
        a.covariances_[i] != b.covariances_[i])
      return false;
  return true;
}

}  // namespace phm::gmm
