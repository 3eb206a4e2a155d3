// phm::health indicators: GMM-NLL and Mahalanobis.
#include <phm/health/indicator.hpp>

#include <map>
#include <mutex>

#include <phm/io.hpp>

#include <Eigen/Cholesky>

#include <cmath>
#include <string>

namespace phm::health {

namespace {

nlohmann::json scaler_json(const std::optional<features::Standardizer>& s) {
  return s ? s->to_json() : nlohmann::json(nullptr);
}

std::optional<features::Standardizer> scaler_from(const nlohmann::json& doc) {
  if (!doc.contains("standardizer") || doc["standardizer"].is_null()) return std::nullopt;
  return features::Standardizer::from_json(doc["standardizer"]);
}

}  // namespace

namespace {

/// @throws phm::invalid_argument unless X has rows and `n_features` columns (values unchecked).
void check_shape(const Eigen::Ref<const Matrix>& X, Index n_features, const char* where) {
  PHM_CHECK(X.rows() > 0, where, "X must have at least one row");
  PHM_CHECK(X.cols() == n_features, where, "X has ", X.cols(), " columns but the indicator was fitted on ",
            n_features, " features");
}

}  // namespace

Matrix HealthIndicator::prepare(const Eigen::Ref<const Matrix>& X, const char* where) const {
  check_shape(X, n_features(), where);
  check_all_finite(X.reshaped(), where, "X");
  return scaler_ ? scaler_->transform(X) : Matrix(X);
}

// ---- GMM-NLL --------------------------------------------------------------------------

GmmNllIndicator::GmmNllIndicator(gmm::GaussianMixture model, std::optional<features::Standardizer> scaler)
    : HealthIndicator(std::move(scaler)), model_(std::move(model)) {
  constexpr const char* where = "phm::health::GmmNllIndicator";
  PHM_CHECK(!model_.empty(), where, "the mixture has no components");
  PHM_CHECK(!scaler_ || scaler_->dimension() == model_.n_features(), where, "the standardizer has ",
            scaler_ ? scaler_->dimension() : 0, " features but the mixture has ", model_.n_features());
}

GmmNllIndicator GmmNllIndicator::fit(const Eigen::Ref<const Matrix>& X_healthy, const GmmNllOptions& options) {
  constexpr const char* where = "phm::health::GmmNllIndicator::fit";
  PHM_CHECK(X_healthy.rows() >= 2 && X_healthy.cols() >= 1, where, "need at least 2 healthy rows, got ",
            X_healthy.rows(), " x ", X_healthy.cols());
  check_all_finite(X_healthy.reshaped(), where, "X_healthy");
  PHM_CHECK(options.n_components >= 0, where, "n_components must be >= 0 (0 = select by BIC), got ",
            options.n_components);
  std::optional<features::Standardizer> scaler;
  if (options.standardize) scaler = features::Standardizer::fit(X_healthy);
  const Matrix Z = scaler ? scaler->transform(X_healthy) : Matrix(X_healthy);
  if (options.n_components > 0) {
    gmm::FitOptions fo = options.select.fit;
    fo.n_components = options.n_components;
    fo.covariance_type = options.select.covariance_types.empty() ? gmm::CovarianceType::full
                                                                 : options.select.covariance_types.front();
    gmm::FitResult r = gmm::fit(Z, fo);
    GmmNllIndicator out(r.model, std::move(scaler));
    out.fit_ = std::move(r);
    return out;
  }
  gmm::SelectionResult sel = gmm::select(Z, options.select);
  GmmNllIndicator out(sel.best_fit.model, std::move(scaler));
  out.fit_ = sel.best_fit;
  out.selection_ = std::move(sel);
  return out;
}

Vector GmmNllIndicator::evaluate(const Eigen::Ref<const Matrix>& X, unsigned threads) const {
  constexpr const char* where = "phm::health::GmmNllIndicator::evaluate";
  // Raw features are scored where they lie: score_samples() checks them (finite) once, and
  // prepare()'s copy would be the only thing it adds.
  Vector nll;
  if (scaler_) {
    nll = model_.score_samples(prepare(X, where), threads);
  } else {
    check_shape(X, n_features(), where);
    nll = model_.score_samples(X, threads);
  }
  nll = -nll;  // Eq. (3): HI = −log p(x), negated in place
  return nll;
}

nlohmann::json GmmNllIndicator::to_json() const {
  return {{"format", "phm.health.gmm_nll"}, {"version", 1}, {"standardizer", scaler_json(scaler_)},
          {"gmm", model_.to_json()}};
}

GmmNllIndicator GmmNllIndicator::from_json(const nlohmann::json& doc) {
  constexpr const char* where = "phm::health::GmmNllIndicator::from_json";
  PHM_CHECK(doc.is_object(), where, "expected a JSON object");
  if (!doc.contains("format") || doc["format"] == "phm.gmm")  // a bare mixture (older `phm gmm fit`, scikit-learn)
    return GmmNllIndicator(gmm::GaussianMixture::from_json(doc), scaler_from(doc));
  (void)io::check_format(doc, "phm.health.gmm_nll", 1, where);
  PHM_CHECK(doc.contains("gmm"), where, "missing \"gmm\"");
  return GmmNllIndicator(gmm::GaussianMixture::from_json(doc["gmm"]), scaler_from(doc));
}

// ---- Mahalanobis ----------------------------------------------------------------------

MahalanobisIndicator::MahalanobisIndicator(Vector mean, Matrix covariance, std::optional<features::Standardizer> scaler)
    : HealthIndicator(std::move(scaler)), model_(std::move(mean), std::move(covariance)) {
  constexpr const char* where = "phm::health::MahalanobisIndicator";
  PHM_CHECK(!scaler_ || scaler_->dimension() == model_.dimension(), where, "the standardizer has ",
            scaler_ ? scaler_->dimension() : 0, " features but the mean has ", model_.dimension());
}

MahalanobisIndicator MahalanobisIndicator::fit(const Eigen::Ref<const Matrix>& X_healthy,
                                               const MahalanobisOptions& options) {
  constexpr const char* where = "phm::health::MahalanobisIndicator::fit";
  const Index N = X_healthy.rows(), d = X_healthy.cols();
  PHM_CHECK(d >= 1 && N >= d + 1, where, "need at least d + 1 = ", d + 1, " healthy rows, got ", N);
  PHM_CHECK(options.ddof == 0 || options.ddof == 1, where, "ddof must be 0 or 1, got ", options.ddof);
  PHM_CHECK(std::isfinite(options.reg_covar) && options.reg_covar >= 0, where, "reg_covar must be finite and >= 0, got ",
            options.reg_covar);
  check_all_finite(X_healthy.reshaped(), where, "X_healthy");
  std::optional<features::Standardizer> scaler;
  if (options.standardize) scaler = features::Standardizer::fit(X_healthy);
  const Matrix Z = scaler ? scaler->transform(X_healthy) : Matrix(X_healthy);
  const Vector mu = Z.colwise().mean().transpose();
  const Matrix D = Z.rowwise() - mu.transpose();  // centred two-pass covariance
  Matrix S = D.transpose() * D / static_cast<double>(N - options.ddof);
  S = 0.5 * (S + S.transpose());
  S.diagonal().array() += options.reg_covar;
  return MahalanobisIndicator(mu, S, std::move(scaler));
}

Vector MahalanobisIndicator::evaluate(const Eigen::Ref<const Matrix>& X) const {
  return model_.squared_distance(prepare(X, "phm::health::MahalanobisIndicator::evaluate"));
}

double MahalanobisIndicator::chi2_threshold(double p) const {
  PHM_CHECK(p > 0 && p < 1, "phm::health::MahalanobisIndicator::chi2_threshold", "p must lie in (0, 1), got ", p);
  return model_.threshold(p);
}

nlohmann::json MahalanobisIndicator::to_json() const {
  const Vector& mean = model_.mean();
  const Matrix& covariance = model_.covariance();
  nlohmann::json cov = nlohmann::json::array();
  for (Index i = 0; i < covariance.rows(); ++i) {
    nlohmann::json row = nlohmann::json::array();
    for (Index j = 0; j < covariance.cols(); ++j) row.push_back(covariance(i, j));
    cov.push_back(std::move(row));
  }
  return {{"format", "phm.health.mahalanobis"},
          {"version", 1},
          {"standardizer", scaler_json(scaler_)},
          {"location_", std::vector<double>(mean.data(), mean.data() + mean.size())},
          {"covariance_", cov}};
}

MahalanobisIndicator MahalanobisIndicator::from_json(const nlohmann::json& doc) {
  constexpr const char* where = "phm::health::MahalanobisIndicator::from_json";
  (void)io::check_format(doc, "phm.health.mahalanobis", 1, where);
  PHM_CHECK(doc.contains("location_") && doc.contains("covariance_"), where,
            "needs \"location_\" and \"covariance_\" (scikit-learn EmpiricalCovariance names)");
  io::JsonReader r(doc, "");  // lenient about other keys: only the two arrays are read here
  const auto loc = r.numbers("location_");
  const auto rows = r.rows("covariance_");
  const auto d = static_cast<Index>(loc.size());
  PHM_CHECK(static_cast<Index>(rows.size()) == d, where, "covariance_ must be ", d, " x ", d);
  Matrix C(d, d);
  for (Index i = 0; i < d; ++i) {
    PHM_CHECK(static_cast<Index>(rows[static_cast<std::size_t>(i)].size()) == d, where, "covariance_ must be ", d,
              " x ", d);
    for (Index j = 0; j < d; ++j) C(i, j) = rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  }
  return MahalanobisIndicator(Eigen::Map<const Vector>(loc.data(), d), C, scaler_from(doc));
}

namespace {

bool builtin_format(const std::string& format) {
  return format == "phm.health.gmm_nll" || format == "phm.gmm" || format == "phm.health.mahalanobis";
}

struct FormatRegistry {
  std::mutex mutex;
  std::map<std::string, IndicatorReader, std::less<>> readers;
};

FormatRegistry& registry() {
  static FormatRegistry r;
  return r;
}

}  // namespace

void register_indicator_format(const std::string& format, IndicatorReader reader) {
  constexpr const char* where = "phm::health::register_indicator_format";
  PHM_CHECK(!format.empty(), where, "format must not be empty");
  PHM_CHECK(!builtin_format(format), where, "format \"", format, "\" is a built-in format");
  PHM_CHECK(static_cast<bool>(reader), where, "the reader of format \"", format, "\" is empty");
  auto& r = registry();
  const std::lock_guard<std::mutex> lock(r.mutex);
  r.readers[format] = std::move(reader);
}

std::unique_ptr<HealthIndicator> indicator_from_json(const nlohmann::json& doc) {
  constexpr const char* where = "phm::health::indicator_from_json";
  PHM_CHECK(doc.is_object() && doc.contains("format") && doc["format"].is_string(), where,
            "expected an object with a \"format\" string");
  const std::string format = doc["format"].get<std::string>();
  if (format == "phm.health.gmm_nll" || format == "phm.gmm") return std::make_unique<GmmNllIndicator>(GmmNllIndicator::from_json(doc));
  if (format == "phm.health.mahalanobis")
    return std::make_unique<MahalanobisIndicator>(MahalanobisIndicator::from_json(doc));
  IndicatorReader reader;
  {
    auto& r = registry();
    const std::lock_guard<std::mutex> lock(r.mutex);
    if (const auto it = r.readers.find(format); it != r.readers.end()) reader = it->second;
  }
  if (reader) return reader(doc);
  phm::detail::raise<invalid_argument>(where, ": unknown format \"", format,
                                       "\" (expected phm.health.gmm_nll, phm.gmm, phm.health.mahalanobis or a "
                                       "format given to register_indicator)");
}

}  // namespace phm::health
