// phm::features::Standardizer — z-scores with statistics fitted on healthy data.
#ifndef PHM_FEATURES_STANDARDIZER_HPP
#define PHM_FEATURES_STANDARDIZER_HPP

#include <phm/core.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace phm::features {

/**
 * @brief Column-wise standardization z = (x − mean) / scale, fitted on reference data
 *        (reference scenario: the healthy training windows) and applied to any data.
 *
 * Statistics are population ones (1/N), computed in two passes so that offset data
 * (values near 1e6 with a small spread) lose no precision — the same convention as
 * scikit-learn's StandardScaler, whose attribute names (`mean_`, `scale_`) the JSON uses.
 * A column with zero spread gets scale 1 (as in scikit-learn), so it maps to 0, not NaN.
 */
class Standardizer {
 public:
  Standardizer() = default;
  /// Identity-free construction from known statistics. @throws on size mismatch or scale <= 0.
  Standardizer(Vector mean, Vector scale) : mean_(std::move(mean)), scale_(std::move(scale)) { validate("Standardizer"); }

  /// Fit on X (N x D, rows are observations). @throws on empty or non-finite X.
  static Standardizer fit(const Eigen::Ref<const Matrix>& X) {
    constexpr const char* where = "phm::features::Standardizer::fit";
    PHM_CHECK(X.rows() > 0 && X.cols() > 0, where, "X must not be empty (got ", X.rows(), " x ", X.cols(), ")");
    check_all_finite(X.reshaped(), where, "X");
    Standardizer s;
    // Mean with one refinement pass (the mean of the residuals), so that offset data keep the
    // digits a plain Σx/N loses; then the population spread of the residuals.
    s.mean_ = X.colwise().mean().transpose();
    s.mean_ += (X.rowwise() - s.mean_.transpose()).colwise().mean().transpose();
    s.scale_ = ((X.rowwise() - s.mean_.transpose()).array().square().colwise().sum() / static_cast<double>(X.rows()))
                   .sqrt()
                   .transpose();
    for (Index j = 0; j < s.scale_.size(); ++j)
      if (!(s.scale_[j] > 0.0)) s.scale_[j] = 1.0;
    return s;
  }

  [[nodiscard]] bool fitted() const noexcept { return mean_.size() > 0; }
  [[nodiscard]] Index dimension() const noexcept { return mean_.size(); }
  [[nodiscard]] const Vector& mean() const noexcept { return mean_; }
  [[nodiscard]] const Vector& scale() const noexcept { return scale_; }

  /// (X − mean) / scale, row by row. @throws if X has the wrong number of columns.
  [[nodiscard]] Matrix transform(const Eigen::Ref<const Matrix>& X) const {
    check_columns(X.cols(), "phm::features::Standardizer::transform");
    return (X.rowwise() - mean_.transpose()).array().rowwise() / scale_.transpose().array();
  }
  /// X·scale + mean: the inverse of transform().
  [[nodiscard]] Matrix inverse_transform(const Eigen::Ref<const Matrix>& Z) const {
    check_columns(Z.cols(), "phm::features::Standardizer::inverse_transform");
    return (Z.array().rowwise() * scale_.transpose().array()).matrix().rowwise() + mean_.transpose();
  }

  /// {"mean_": [...], "scale_": [...]} (scikit-learn's StandardScaler attribute names).
  [[nodiscard]] nlohmann::json to_json() const {
    return {{"mean_", std::vector<double>(mean_.data(), mean_.data() + mean_.size())},
            {"scale_", std::vector<double>(scale_.data(), scale_.data() + scale_.size())}};
  }
  static Standardizer from_json(const nlohmann::json& j) {
    constexpr const char* where = "phm::features::Standardizer::from_json";
    PHM_CHECK(j.is_object() && j.contains("mean_") && j.contains("scale_"), where,
              "expected an object with \"mean_\" and \"scale_\"");
    const auto m = j.at("mean_").get<std::vector<double>>();
    const auto s = j.at("scale_").get<std::vector<double>>();
    return Standardizer(Eigen::Map<const Vector>(m.data(), static_cast<Index>(m.size())),
                        Eigen::Map<const Vector>(s.data(), static_cast<Index>(s.size())));
  }

 private:
  void validate(const char* where) const {
    PHM_CHECK(mean_.size() == scale_.size(), where, "mean has ", mean_.size(), " entries but scale has ", scale_.size());
    check_all_finite(mean_, where, "mean");
    for (Index j = 0; j < scale_.size(); ++j)
      PHM_CHECK(std::isfinite(scale_[j]) && scale_[j] > 0, where, "scale[", j, "] must be positive, got ", scale_[j]);
  }
  void check_columns(Index cols, const char* where) const {
    PHM_CHECK(fitted(), where, "the standardizer has not been fitted");
    PHM_CHECK(cols == mean_.size(), where, "X has ", cols, " columns but the standardizer was fitted on ", mean_.size());
  }

  Vector mean_;
  Vector scale_;
};

}  // namespace phm::features

#endif  // PHM_FEATURES_STANDARDIZER_HPP
