// phm::label_runs — runs of equal labels.
#include <phm/core/label_runs.hpp>

#include <map>

namespace phm {

std::string LabelRun::name() const {
  return occurrence == 1 ? label : label + " (" + std::to_string(occurrence) + ")";
}

std::vector<LabelRun> label_runs(const std::vector<std::string>& labels) {
  std::vector<LabelRun> runs;
  std::map<std::string, int> seen;
  std::size_t begin = 0;
  for (std::size_t i = 1; i <= labels.size(); ++i) {
    if (i < labels.size() && labels[i] == labels[begin]) continue;
    const std::string& label = labels[begin];
    runs.push_back({label, static_cast<Index>(begin), static_cast<Index>(i), ++seen[label]});
    begin = i;
  }
  return runs;
}

}  // namespace phm
