// The report of `phm reproduce`: report.md, the figures equivalent to the paper's
// Fig. 3–8 as PNG, and the CSV/JSON artifacts of every stage (docs/reproduce.md).
#ifndef PHM_EXAMPLES_PHM_REPORT_HPP
#define PHM_EXAMPLES_PHM_REPORT_HPP

#include <phm/pipeline.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace phm::cli {

/// One of the paper's claims set against what this run measured.
struct ClaimCheck {
  std::string claim;     ///< the paper's words, paraphrased
  std::string measured;  ///< what this run found, with numbers
  bool reproduced = false;
  std::string reason;    ///< why not (or the caveat), when useful
};

/// The paper's three qualitative claims, checked on `results`.
[[nodiscard]] std::vector<ClaimCheck> check_claims(const pipeline::Results& results);

/// Write everything into `out_dir` (created if needed). Figures are skipped, and the report
/// says so, when gnuplot is missing. Returns the files written (relative to out_dir).
std::vector<std::string> write_report(const pipeline::Results& results, const std::filesystem::path& out_dir);

}  // namespace phm::cli

#endif  // PHM_EXAMPLES_PHM_REPORT_HPP
