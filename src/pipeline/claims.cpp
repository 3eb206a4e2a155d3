// The paper's claims against a run (include/phm/pipeline/claims.hpp).
#include <phm/pipeline/claims.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace phm::pipeline {

namespace {

std::string fixed(double v, int digits) {
  if (std::isnan(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string percent(double v) { return fixed(100.0 * v, 1) + " %"; }

/// Claim 1: the GMM-NLL HI increases with degradation across the modes (Fig. 6).
ClaimCheck hi_increases(const Results& r, const ClaimThresholds& th) {
  const auto gmm = r.indicator_index("gmm");
  const auto& quality = r.indicators[gmm].quality;
  double healthy_max = -INFINITY;
  Vector medians(static_cast<Index>(r.modes.size()));
  int above = 0, degraded = 0;
  for (std::size_t k = 0; k < r.modes.size(); ++k) {
    const auto& m = r.modes[k];
    medians[static_cast<Index>(k)] = m.indicators[gmm].median_hi;
    if (m.healthy) healthy_max = std::max(healthy_max, m.indicators[gmm].median_hi);
  }
  for (const auto& m : r.modes)
    if (!m.healthy) {
      ++degraded;
      above += m.indicators[gmm].median_hi > healthy_max ? 1 : 0;
    }
  const double rho = medians.size() >= 2 ? spearman_with_order(medians) : 0.0;
  ClaimCheck c;
  c.claim = "The GMM-NLL health indicator increases with degradation across the modes (Fig. 6).";
  c.measured = std::to_string(above) + " of " + std::to_string(degraded) +
               " degraded modes have a median HI above every healthy mode's; Spearman rank correlation of the mode "
               "medians with the mode order = " +
               fixed(rho, 3) + "; mode-median monotonicity = " + fixed(quality.median_monotonicity, 3) + ".";
  c.reproduced = degraded > 0 && above == degraded && rho > th.min_spearman;
  if (!c.reproduced)
    c.reason = "the ordering is not strict: the table's modes are not ordered by one severity parameter (M5 has a "
               "smaller bearing torque than M4, for example), and modes whose parameters differ little from the "
               "healthy ones are not separated by the noise level of the reference scenario.";
  else if (quality.median_monotonicity < 1)
    c.reason = "the trend is not strictly monotone from mode to mode: the modes are ordered by the paper's table, "
               "not by a single severity parameter.";
  return c;
}

/// Claim 2: healthy data are multi-modal, so one Gaussian (Mahalanobis) is unreliable (Fig. 4-5).
ClaimCheck mahalanobis_unreliable(const Results& r, const ClaimThresholds& th) {
  const auto& gmm = r.indicator("gmm").quality;
  const auto& maha = r.indicator("mahalanobis").quality;
  const auto& best = r.selection.candidates[r.selection.best];
  const double nominal = 1 - r.config.features.mahalanobis_level;
  ClaimCheck c;
  c.claim = "Healthy data are multi-modal under trapezoidal operation, so a single-Gaussian Mahalanobis indicator is "
            "unreliable (Fig. 4-5).";
  c.measured = "BIC prefers K = " + std::to_string(best.n_components) + " components for the healthy windows; the " +
               fixed(100 * r.config.features.mahalanobis_level, 0) + " % chi-square threshold flags " +
               percent(r.mahalanobis_false_alarm) + " of held-out healthy windows (nominal " + percent(nominal) +
               ", in-sample " + percent(r.mahalanobis_false_alarm_in_sample) +
               "); worst-mode AUC against healthy: GMM-NLL " + fixed(gmm.min_auc, 3) + ", Mahalanobis " +
               fixed(maha.min_auc, 3) + "; mode-median monotonicity: GMM-NLL " + fixed(gmm.median_monotonicity, 3) +
               ", Mahalanobis " + fixed(maha.median_monotonicity, 3) + ".";
  const bool multimodal = best.n_components >= th.min_components;
  const bool fa_off = r.mahalanobis_false_alarm >= th.false_alarm_factor * nominal;
  const bool worse = maha.min_auc < gmm.min_auc || maha.median_monotonicity < gmm.median_monotonicity;
  c.reproduced = multimodal && (fa_off || worse);
  if (!multimodal) c.reason = "BIC finds a single cluster in the healthy windows of this run.";
  else if (!c.reproduced)
    c.reason = "the healthy set is multi-modal, but on these data the Mahalanobis indicator is not measurably worse.";
  else if (!fa_off)
    c.reason = "the false-alarm rate stays near nominal; the unreliability shows in the separation/ordering metrics.";
  return c;
}

/// Claim 3: under the most severe condition (the last mode) the predicted life is ~40 % (§6).
ClaimCheck severe_life(const Results& r, const ClaimThresholds& th) {
  const auto& m = r.modes.back();
  ClaimCheck c;
  c.claim = "Under the most severe condition the predicted remaining life drops to about " +
            fixed(100 * th.severe_rul, 0) + " % of nominal (Sec. 6).";
  if (!r.lstm_trained) {
    c.measured = "the LSTM stage was disabled in this configuration.";
    c.reason = "not run";
    return c;
  }
  const double target = m.sequence_target.size() ? health::median(m.sequence_target) : std::nan("");
  c.measured = "median predicted Normalized-RUL of " + m.name + " = " + fixed(m.median_prediction, 3) + " (test part " +
               fixed(m.median_test_prediction, 3) + "); its §5 mode-level value is " +
               fixed(m.indicators[r.indicator_index("gmm")].mode_rul, 3) + " and its median sequence target " +
               fixed(target, 3) + ".";
  c.reproduced = std::abs(m.median_prediction - th.severe_rul) <= th.severe_rul_tolerance;
  if (!c.reproduced)
    c.reason = "the LSTM follows its target, the per-window Normalized-RUL of §5; with the reference scenario's "
               "noise level and the 7-sigma failure reference that target is " +
               fixed(target, 3) + " for " + m.name +
               ", so the prediction lands there rather than at the paper's 0.4 (the paper does not publish the "
               "noise, spring-damper and disturbance-frequency values that fix this level).";
  return c;
}

}  // namespace

std::vector<ClaimCheck> check_claims(const Results& results, const ClaimThresholds& thresholds) {
  PHM_CHECK(!results.modes.empty() && !results.selection.candidates.empty(), "phm::pipeline::check_claims",
            "the results hold no modes or no GMM selection (run() did not complete)");
  return {hi_increases(results, thresholds), mahalanobis_unreliable(results, thresholds),
          severe_life(results, thresholds)};
}

}  // namespace phm::pipeline
