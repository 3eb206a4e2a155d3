// Cutting a labelled signal into runs of equal labels (docs/conventions.md, "Labelled signals").
//
// A recorded or simulated file that holds several modes one after another carries a label
// column; every maximal run of consecutive equal labels is one segment. The pipeline, the
// `phm features` tool and the section examples all segment this way, through this function.
#ifndef PHM_CORE_LABEL_RUNS_HPP
#define PHM_CORE_LABEL_RUNS_HPP

#include <phm/core/types.hpp>

#include <string>
#include <vector>

namespace phm {

/// One run of equal labels: rows [begin, end) of the labelled table.
struct LabelRun {
  std::string label;
  Index begin = 0;
  Index end = 0;
  /// 1 for the first run with this label, 2 for the second, ... (a label may come back).
  int occurrence = 1;

  [[nodiscard]] Index size() const noexcept { return end - begin; }
  /// `label`, or `label (n)` for the n-th occurrence (n >= 2): unique across the runs.
  [[nodiscard]] std::string name() const;
};

/// The maximal runs of equal consecutive labels, in order; empty for no labels.
[[nodiscard]] std::vector<LabelRun> label_runs(const std::vector<std::string>& labels);

}  // namespace phm

#endif  // PHM_CORE_LABEL_RUNS_HPP
