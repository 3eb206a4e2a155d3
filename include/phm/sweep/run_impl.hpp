// Definition of run_sweep (include/phm/sweep/run.hpp).
#ifndef PHM_SWEEP_RUN_IMPL_HPP
#define PHM_SWEEP_RUN_IMPL_HPP

#include <phm/sweep/run.hpp>

#include <algorithm>
#include <utility>

namespace phm::sweep {

/// A sweep folder's runner, shared by pipeline sweeps and fleet scoring: `layout` gives the
/// table, `echo` the document that identifies the work (design.json), `task` one row.
template <Executor E>
SweepSummary run_records(const std::filesystem::path& dir, const nlohmann::json& echo, const ResultsLayout& layout,
                         const PointTask& task, E& executor, const SweepOptions& options) {
  SweepSummary summary;
  if (!executor.writes()) {  // a serving rank: points come from the writer
    executor.run({}, task, {});
    return summary;
  }
  const std::size_t total = layout.values.size();
  std::vector<PointRecord> records;
  const auto todo = detail::prepare_folder(dir, echo, records, total);
  summary.points = total;
  summary.resumed = records.size();
  if (options.progress) options.progress("sweep", records.size(), total);
  executor.run(todo, task, [&](PointRecord&& record) {
    detail::save_checkpoint(dir, record);
    records.push_back(std::move(record));
    ++summary.computed;
    if (options.progress) options.progress("sweep", records.size(), total);
  });
  detail::write_tables(dir, layout, records);
  for (const auto& r : records)
    if (!r.ok) summary.failed.push_back(r);
  return summary;
}

template <Executor E>
SweepSummary run_sweep(const Design& design, const std::filesystem::path& dir, E& executor,
                       const SweepOptions& options) {
  return run_records(dir, design_to_json(design), detail::pipeline_layout(design),
                     [&design](std::size_t i) { return evaluate_point(design, i); }, executor, options);
}

}  // namespace phm::sweep

#endif  // PHM_SWEEP_RUN_IMPL_HPP
