// phm::features multi-modality diagnostics of the Mahalanobis baseline.
#include <phm/features/diagnostics.hpp>

#include <phm/features/chi_square.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>

namespace phm::features {

namespace {

void check_no_nan(const Eigen::Ref<const Vector>& v, const char* where, const char* name) {
  for (Index i = 0; i < v.size(); ++i)
    PHM_CHECK(!std::isnan(v[i]), where, name, " contains NaN at index ", i);
}

}  // namespace

double median(const Eigen::Ref<const Vector>& values) {
  constexpr const char* where = "phm::features::median";
  PHM_CHECK(values.size() > 0, where, "values are empty");
  check_no_nan(values, where, "values");
  std::vector<double> v(values.begin(), values.end());
  const auto mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  const double lower = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

double exceedance_rate(const Eigen::Ref<const Vector>& values, double threshold) {
  if (values.size() == 0) return 0.0;
  return static_cast<double>((values.array() > threshold).count()) / static_cast<double>(values.size());
}

double false_alarm_rate(const MahalanobisModel& model, const Eigen::Ref<const Matrix>& healthy, double level) {
  PHM_CHECK(healthy.rows() > 0, "phm::features::false_alarm_rate", "healthy has no rows");
  return exceedance_rate(model.squared_distance(healthy), model.threshold(level));
}

GaussianFitCheck gaussian_fit_check(const MahalanobisModel& model, const Eigen::Ref<const Matrix>& healthy, double level) {
  PHM_CHECK(healthy.rows() > 0, "phm::features::gaussian_fit_check", "healthy has no rows");
  const Vector d2 = model.squared_distance(healthy);
  const auto dof = static_cast<double>(model.dimension());
  GaussianFitCheck c;
  c.level = level;
  c.mean_d2 = d2.mean();
  c.median_d2 = median(d2);
  c.chi2_median = chi_square_quantile(0.5, dof);
  c.exceedance = exceedance_rate(d2, model.threshold(level));
  std::vector<double> v(d2.begin(), d2.end());
  std::sort(v.begin(), v.end());
  const auto n = static_cast<double>(v.size());
  double ks = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double f = chi_square_cdf(v[i], dof);
    ks = std::max({ks, static_cast<double>(i + 1) / n - f, f - static_cast<double>(i) / n});
  }
  c.ks_statistic = ks;
  return c;
}

std::vector<ModeSeparation> mode_separation(const MahalanobisModel& model, const Eigen::Ref<const Matrix>& X,
                                            const std::vector<std::string>& labels,
                                            const Eigen::Ref<const Matrix>& reference, double level) {
  constexpr const char* where = "phm::features::mode_separation";
  PHM_CHECK(static_cast<Index>(labels.size()) == X.rows(), where, "labels has ", labels.size(),
            " entries but X has ", X.rows(), " rows");
  PHM_CHECK(reference.rows() > 0, where, "reference has no rows");
  const Vector d2 = model.squared_distance(X);
  const Vector ref_d2 = model.squared_distance(reference);
  const double thr = model.threshold(level);
  std::vector<std::string> order;
  for (const auto& l : labels)
    if (std::find(order.begin(), order.end(), l) == order.end()) order.push_back(l);
  std::vector<ModeSeparation> out;
  for (const auto& label : order) {
    std::vector<Index> rows;
    for (std::size_t r = 0; r < labels.size(); ++r)
      if (labels[r] == label) rows.push_back(static_cast<Index>(r));
    Vector m(static_cast<Index>(rows.size()));
    Matrix xm(static_cast<Index>(rows.size()), X.cols());
    for (std::size_t r = 0; r < rows.size(); ++r) {
      m[static_cast<Index>(r)] = d2[rows[r]];
      xm.row(static_cast<Index>(r)) = X.row(rows[r]);
    }
    ModeSeparation s;
    s.label = label;
    s.count = m.size();
    s.median_d2 = median(m);
    s.mean_d2 = m.mean();
    s.exceedance = exceedance_rate(m, thr);
    s.centroid_d2 = model.squared_distance(xm.colwise().mean())[0];
    s.auc_vs_reference = rank_auc(m, ref_d2);
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace phm::features
