// phm::pipeline::detail::stack_modes — the per-mode rows of Results, one mode after another
// (internal to src/pipeline; used by run.cpp and artifacts.cpp).
#ifndef PHM_SRC_PIPELINE_DETAIL_STACK_MODES_HPP
#define PHM_SRC_PIPELINE_DETAIL_STACK_MODES_HPP

#include <phm/pipeline/run.hpp>

#include <string>
#include <type_traits>
#include <vector>

namespace phm::pipeline::detail {

/// get(m) of every mode (only the healthy ones when `healthy_only`) stacked by rows; get returns
/// a Vector or a Matrix (all with the same columns). With `names`, the mode name once per row.
template <class Get>
auto stack_modes(const std::vector<ModeResult>& modes, bool healthy_only, Get get,
                 std::vector<std::string>* names = nullptr) {
  using Block = std::remove_cvref_t<decltype(get(modes.front()))>;
  Index rows = 0, cols = 1;
  for (const auto& m : modes) {
    cols = get(m).cols();  // every mode's, so that no healthy mode still gives the right width
    if (!healthy_only || m.healthy) rows += get(m).rows();
  }
  Block out(rows, Block::ColsAtCompileTime == 1 ? 1 : cols);
  Index at = 0;
  for (const auto& m : modes) {
    if (healthy_only && !m.healthy) continue;
    const auto& part = get(m);
    out.middleRows(at, part.rows()) = part;
    if (names) names->insert(names->end(), static_cast<std::size_t>(part.rows()), m.name);
    at += part.rows();
  }
  return out;
}

}  // namespace phm::pipeline::detail

#endif  // PHM_SRC_PIPELINE_DETAIL_STACK_MODES_HPP
