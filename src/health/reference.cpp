// phm::health references and Normalized-RUL (Eqs. (4)–(6) of the paper).
#include <phm/health/metrics.hpp>
#include <phm/health/reference.hpp>

#include <algorithm>
#include <cmath>
#include <set>

namespace phm::health {

double median(const Eigen::Ref<const Vector>& values) {
  constexpr const char* where = "phm::health::median";
  PHM_CHECK(values.size() > 0, where, "values must not be empty");
  check_all_finite(values, where, "values");
  std::vector<double> v(values.data(), values.data() + values.size());
  const auto n = v.size(), mid = n / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double hi = v[mid];
  if (n % 2 == 1) return hi;
  const double lo = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lo + hi);
}

double quantile(const Eigen::Ref<const Vector>& values, double p) {
  constexpr const char* where = "phm::health::quantile";
  PHM_CHECK(values.size() > 0, where, "values must not be empty");
  PHM_CHECK(p >= 0 && p <= 1, where, "p must lie in [0, 1], got ", p);
  check_all_finite(values, where, "values");
  std::vector<double> v(values.data(), values.data() + values.size());
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] + f * (v[i + 1] - v[i]) : v[i];
}

HealthReference HealthReference::from_healthy(const Eigen::Ref<const Vector>& hi_healthy, double k, int ddof) {
  constexpr const char* where = "phm::health::HealthReference::from_healthy";
  PHM_CHECK(std::isfinite(k) && k > 0, where, "k must be positive, got ", k);
  PHM_CHECK(ddof == 0 || ddof == 1, where, "ddof must be 0 or 1, got ", ddof);
  PHM_CHECK(hi_healthy.size() > ddof, where, "need more than ", ddof, " healthy values, got ", hi_healthy.size());
  HealthReference r;
  r.hi_h = median(hi_healthy);
  const double mean = hi_healthy.mean();
  r.sigma_h = std::sqrt((hi_healthy.array() - mean).square().sum() / static_cast<double>(hi_healthy.size() - ddof));
  PHM_CHECK(r.sigma_h > 0, where, "the healthy HI has zero spread: HI_F = HI_H and Eq. (5) is undefined");
  r.k = k;
  r.hi_f = r.hi_h + k * r.sigma_h;
  return r;
}

double HealthReference::normalized_rul(double hi) const noexcept {
  const double v = 1.0 - (hi - hi_h) / (hi_f - hi_h);
  return std::min(1.0, std::max(0.0, v));
}

Vector HealthReference::normalized_rul(const Eigen::Ref<const Vector>& hi) const {
  Vector out(hi.size());
  for (Index i = 0; i < hi.size(); ++i) out[i] = normalized_rul(hi[i]);
  return out;
}

std::map<int, double> mode_medians(const Eigen::Ref<const Vector>& hi, const std::vector<int>& modes) {
  constexpr const char* where = "phm::health::mode_medians";
  PHM_CHECK(hi.size() == static_cast<Index>(modes.size()), where, "hi has ", hi.size(), " values but modes has ",
            modes.size());
  PHM_CHECK(hi.size() > 0, where, "hi must not be empty");
  std::map<int, double> out;
  for (int m : std::set<int>(modes.begin(), modes.end())) out[m] = median(select_modes(hi, modes, {m}));
  return out;
}

Vector select_modes(const Eigen::Ref<const Vector>& hi, const std::vector<int>& modes, const std::vector<int>& which) {
  PHM_CHECK(hi.size() == static_cast<Index>(modes.size()), "phm::health::select_modes", "hi has ", hi.size(),
            " values but modes has ", modes.size());
  std::vector<double> v;
  for (std::size_t i = 0; i < modes.size(); ++i)
    if (std::find(which.begin(), which.end(), modes[i]) != which.end()) v.push_back(hi[static_cast<Index>(i)]);
  return Eigen::Map<const Vector>(v.data(), static_cast<Index>(v.size()));
}

std::vector<ModeSummary> mode_table(const Eigen::Ref<const Vector>& hi, const std::vector<int>& modes,
                                    const HealthReference& reference, const std::vector<int>& healthy_modes) {
  constexpr const char* where = "phm::health::mode_table";
  const Vector healthy = select_modes(hi, modes, healthy_modes);
  PHM_CHECK(healthy.size() > 0, where, "no rows carry one of the healthy mode labels");
  std::vector<ModeSummary> out;
  for (const auto& [m, med] : mode_medians(hi, modes)) {
    const Vector v = select_modes(hi, modes, {m});
    ModeSummary s;
    s.mode = m;
    s.count = v.size();
    s.median = med;
    s.mean = v.mean();
    s.std = std::sqrt((v.array() - s.mean).square().mean());
    s.q05 = quantile(v, 0.05);
    s.q95 = quantile(v, 0.95);
    s.normalized_rul = reference.normalized_rul(med);
    s.median_window_rul = median(reference.normalized_rul(v));
    s.beyond_failure = static_cast<double>((v.array() >= reference.hi_f).count()) / static_cast<double>(v.size());
    s.auc = rank_auc(v, healthy);
    out.push_back(s);
  }
  return out;
}

}  // namespace phm::health
