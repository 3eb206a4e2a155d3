// The paper's three qualitative claims, checked on a pipeline run (docs/reproduce.md, "Claims").
#ifndef PHM_PIPELINE_CLAIMS_HPP
#define PHM_PIPELINE_CLAIMS_HPP

#include <phm/pipeline/run.hpp>

#include <string>
#include <vector>

namespace phm::pipeline {

/**
 * @brief The thresholds that turn measured numbers into "reproduced" / "not reproduced".
 *        They are our reading of the paper's qualitative wording; docs/reproduce.md gives the
 *        reason for each value.
 */
struct ClaimThresholds {
  /// Claim 1 (Fig. 6, HI grows with degradation): Spearman correlation of the mode medians of
  /// the GMM-NLL HI with the mode order must exceed this ("a clear upward trend").
  double min_spearman = 0.7;
  /// Claim 2 (Fig. 4-5, healthy data multi-modal): BIC must prefer at least this many components.
  Index min_components = 2;
  /// Claim 2: the held-out false-alarm rate of the χ² threshold counts as "unreliable" at this
  /// multiple of the nominal rate 1 − level or more.
  double false_alarm_factor = 2;
  /// Claim 3 (§6, most severe mode): the paper's predicted remaining life, fraction of nominal...
  double severe_rul = 0.4;
  /// ...and the distance from it that still counts as "about".
  double severe_rul_tolerance = 0.1;
};

/// One of the paper's claims set against what this run measured.
struct ClaimCheck {
  std::string claim;     ///< the paper's words, paraphrased
  std::string measured;  ///< what this run found, with numbers
  bool reproduced = false;
  std::string reason;    ///< why not (or the caveat), when useful
};

/**
 * @brief The paper's three claims, checked on `results`: (1) the GMM-NLL HI increases with
 *        degradation (Fig. 6), (2) healthy data are multi-modal so one Gaussian is unreliable
 *        (Fig. 4-5), (3) the most severe mode (the last one) is predicted near 40 % life (§6).
 */
[[nodiscard]] std::vector<ClaimCheck> check_claims(const Results& results, const ClaimThresholds& thresholds = {});

}  // namespace phm::pipeline

#endif  // PHM_PIPELINE_CLAIMS_HPP
