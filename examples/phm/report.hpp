// The report of `phm reproduce`: report.md, the figures equivalent to the paper's
// Fig. 3–8 as PNG, and the CSV/JSON artifacts of every stage (docs/reproduce.md).
#ifndef PHM_EXAMPLES_PHM_REPORT_HPP
#define PHM_EXAMPLES_PHM_REPORT_HPP

#include <phm/pipeline.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace phm::cli {

/// Write everything into `out_dir` (created if needed). Figures are skipped, and the report
/// says so, when gnuplot is missing. Returns the files written (relative to out_dir).
std::vector<std::string> write_report(const pipeline::Results& results, const std::filesystem::path& out_dir);

}  // namespace phm::cli

#endif  // PHM_EXAMPLES_PHM_REPORT_HPP
