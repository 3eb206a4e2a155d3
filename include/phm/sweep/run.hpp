// phm::sweep run — one point = one pipeline run; executors hand points to threads or MPI
// ranks; a sweep folder keeps every finished point so a killed sweep resumes (docs/sweep.md).
#ifndef PHM_SWEEP_RUN_HPP
#define PHM_SWEEP_RUN_HPP

#include <phm/core.hpp>
#include <phm/sweep/design.hpp>

#include <nlohmann/json.hpp>

#include <concepts>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace phm::sweep {

/// One finished point (or fleet unit): its result cells, or the reason it failed.
struct PointRecord {
  std::size_t index = 0;
  bool ok = false;
  std::string error;               ///< why it failed (the exception's message)
  std::vector<std::string> cells;  ///< one per column of the results table (without index/status/error)
  double seconds = 0;              ///< wall time; kept out of results.csv (it differs run to run)
  int rank = 0;                    ///< MPI rank that computed it (0 for threads)
};

[[nodiscard]] nlohmann::json record_to_json(const PointRecord& record);
/// @throws phm::invalid_argument naming `where` (a checkpoint file) on a malformed record.
[[nodiscard]] PointRecord record_from_json(const nlohmann::json& doc, std::string_view where);

/// Computes point `index`; never throws (a failure is a record with ok = false).
using PointTask = std::function<PointRecord(std::size_t index)>;
/// Receives each finished point, one call at a time, on the thread that called run() of the
/// process that writes (rank 0 under MPI).
using PointSink = std::function<void(PointRecord&&)>;

/**
 * @brief What runs points: `run(todo, task, sink)` evaluates `task` on every index of `todo`
 *        (any order, any thread or process) and hands each record to `sink`; `writes()` is true
 *        in the one process that receives records and writes outputs. A process for which
 *        writes() is false serves points handed to it by the writer; its `todo` is ignored.
 */
template <class E>
concept Executor = requires(E& e, const std::vector<std::size_t>& todo, const PointTask& task, const PointSink& sink) {
  { e.run(todo, task, sink) } -> std::same_as<void>;
  { e.writes() } -> std::convertible_to<bool>;
};

/// Points on `threads` worker threads of this process (0 = hardware concurrency), handed out
/// one at a time from a shared counter, so a slow point holds up only its own thread.
class ThreadExecutor {
 public:
  explicit ThreadExecutor(unsigned threads = 0) : threads_(threads) {}
  void run(const std::vector<std::size_t>& todo, const PointTask& task, const PointSink& sink);
  [[nodiscard]] static constexpr bool writes() noexcept { return true; }

 private:
  unsigned threads_;
};

/// Column names of a pipeline point's result cells (PointRecord::cells of evaluate_point).
[[nodiscard]] std::vector<std::string> result_columns();
/// Run point `index` of `design` through the pipeline and the claims checker (never throws).
[[nodiscard]] PointRecord evaluate_point(const Design& design, std::size_t index);

/// A table of records: "index", the parameter names, the result columns, "status", "error".
struct ResultsLayout {
  std::vector<std::string> parameters;  ///< one cell per point from `values`
  std::vector<std::vector<std::string>> values;
  std::vector<std::string> columns;     ///< PointRecord::cells, in order
};

struct SweepOptions {
  /// `progress("sweep", done, total)` after every finished point (done counts resumed points).
  ProgressCallback progress;
};

/// What a sweep did. Only the writing process fills it.
struct SweepSummary {
  std::size_t points = 0, resumed = 0, computed = 0;
  std::vector<PointRecord> failed;  ///< index and reason of every failed point, in index order
};

namespace detail {
/// The folder's state before the run: validates or writes design.json, loads the checkpoints
/// (DIR/points/<index>.json) and returns the indices still to run.
std::vector<std::size_t> prepare_folder(const std::filesystem::path& dir, const nlohmann::json& design_echo,
                                        std::vector<PointRecord>& finished, std::size_t total);
/// Save one finished point atomically (DIR/points/<index>.json).
void save_checkpoint(const std::filesystem::path& dir, const PointRecord& record);
/// results.csv (byte-identical whatever the executor) and times.csv (wall times, ranks).
void write_tables(const std::filesystem::path& dir, const ResultsLayout& layout, std::vector<PointRecord>& records);
/// Parameter cells of every point of `design`.
ResultsLayout pipeline_layout(const Design& design);
}  // namespace detail

/**
 * @brief Run every point of `design` not yet in `dir` with `executor`, checkpointing each one,
 *        then write DIR/results.csv and DIR/times.csv (docs/sweep.md, "Sweep folder").
 *        A failed point is a row with status "failed" and its reason; the others are kept.
 * @throws phm::invalid_argument when `dir` holds another design; phm::runtime_error on I/O errors.
 */
template <Executor E>
SweepSummary run_sweep(const Design& design, const std::filesystem::path& dir, E& executor,
                       const SweepOptions& options = {});

}  // namespace phm::sweep

#include <phm/sweep/run_impl.hpp>

#endif  // PHM_SWEEP_RUN_HPP
