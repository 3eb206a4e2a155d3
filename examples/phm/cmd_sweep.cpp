// `phm sweep`: a parameter sweep over the pipeline (docs/sweep.md), on threads or MPI ranks.
//
//   phm sweep --config sweep.json --out out/sweep               # threads of this machine
//   phm sweep --config sweep.json --out out/sweep --threads 1
//   mpirun -np 8 phm sweep --config sweep.json --out out/sweep  # rank 0 writes, every rank computes
//   phm fleet --model out/paper/gmm_indicator.json --out out/fleet units/*.csv   # one row per unit
//
// Every finished point is saved at once in DIR/points/; the same command on the same --out
// continues a killed sweep. results.csv is the same bytes for any thread or rank count.
#include "command.hpp"

#include <phm/io.hpp>
#include <phm/sweep.hpp>
#include <phm/sweep/mpi_module.hpp>

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <optional>

namespace {

struct SweepArgs {
  std::string config, out, mpi = "auto";
  unsigned threads = 0;
  bool quiet = false;
};

/// "[sweep] 12/64 points, about 52 s left", one line per finished row.
class SweepProgress {
 public:
  SweepProgress(bool quiet, const char* what) : quiet_(quiet), what_(what) {}
  void operator()(std::size_t done, std::size_t total) {
    if (quiet_) return;
    if (first_ == npos) first_ = done;  // resumed points cost nothing this run
    const double elapsed = clock_.seconds();
    const std::size_t run = done - first_;
    std::fprintf(stderr, "[sweep] %zu/%zu %s", done, total, what_);
    if (run > 0 && done < total)
      std::fprintf(stderr, ", about %.0f s left", elapsed / static_cast<double>(run) * static_cast<double>(total - done));
    std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  bool quiet_;
  const char* what_;
  std::size_t first_ = npos;
  phm::cli::Stopwatch clock_;
};

/// Run `job(executor, options)` (a sweep or a fleet scoring), report it and turn failed points
/// into one error. `what` names the rows: "points" or "units".
template <class Executor, class Job>
void run_job(const SweepArgs& a, Executor& executor, const char* what, Job&& job) {
  const bool quiet = a.quiet || !executor.writes();
  SweepProgress progress(quiet, what);
  phm::sweep::SweepOptions options;
  options.progress = [&](std::string_view, std::size_t done, std::size_t total) { progress(done, total); };
  const phm::cli::Stopwatch clock;
  const phm::sweep::SweepSummary summary = job(executor, options);
  if (!executor.writes()) return;
  if (!quiet)
    std::cerr << (std::string(what) == "units" ? "phm fleet: " : "phm sweep: ") << summary.points << ' ' << what << " (" << summary.resumed << " resumed, " << summary.computed
              << " run, " << summary.failed.size() << " failed) in " << clock.seconds() << " s; "
              << (std::filesystem::path(a.out) / "results.csv").string() << '\n';
  if (!summary.failed.empty()) {
    const auto& f = summary.failed.front();
    const std::string row = std::string(what) == "units" ? "unit " : "point ";
    phm::detail::raise<phm::runtime_error>(std::string(what) == "units" ? "fleet: " : "sweep: ", row, f.index,
                                           " failed: ", f.error, " (", summary.failed.size(), " of ", summary.points,
                                           " ", what, " failed; the finished ones are kept in ", a.out,
                                           ", rerun the same command to retry the failed ones)");
  }
}

/// The job on threads, or on MPI ranks when started by mpirun/srun (or --mpi on). Only then is the
/// MPI module opened (phm/sweep/mpi_module.hpp): a run on threads never maps libmpi.
template <class Job>
void with_executor(const SweepArgs& a, const CLI::App& cmd, const char* what, Job&& job) {
  const bool use_mpi = a.mpi == "on" || (a.mpi == "auto" && phm::sweep::launched_by_mpi());
  if (!use_mpi) {
    phm::sweep::ThreadExecutor executor(a.threads);
    run_job(a, executor, what, job);
    return;
  }
  // Under MPI every rank computes one point at a time; --threads adds worker threads on rank 0 only.
  phm::sweep::MpiModuleExecutor executor(cmd.count("--threads") ? a.threads : 1u,
                                         a.mpi == "on" ? "--mpi on" : "--mpi auto (started by an MPI launcher)");
  run_job(a, executor, what, job);
}

void run(const SweepArgs& a, const CLI::App& cmd) {
  const auto design = phm::io::read_json(a.config, [](const auto& doc) { return phm::sweep::design_from_json(doc); });
  with_executor(a, cmd, "points", [&](auto& executor, const phm::sweep::SweepOptions& options) {
    return phm::sweep::run_sweep(design, a.out, executor, options);
  });
}

struct FleetArgs : SweepArgs {
  std::string model;
  std::vector<std::string> units;
  std::optional<double> hi_h, hi_f;
};

void run_fleet(const FleetArgs& a, const CLI::App& cmd) {
  std::vector<std::filesystem::path> units(a.units.begin(), a.units.end());
  const auto fleet = phm::io::read_json(a.model, [&](const auto& doc) {
    return phm::sweep::fleet_scoring(doc, units, a.hi_h, a.hi_f);
  });
  with_executor(a, cmd, "units", [&](auto& executor, const phm::sweep::SweepOptions& options) {
    return phm::sweep::score_fleet(fleet, a.out, executor, options);
  });
}

void add_executor_options(CLI::App* cmd, SweepArgs& args) {
  cmd->add_option("--threads", args.threads,
                  "rows run at once (0 = all cores); under MPI: worker threads on rank 0 (default 1)");
  cmd->add_option("--mpi", args.mpi, "auto: MPI when started by mpirun/srun; on; off")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args.quiet, "no progress on stderr");
}

void setup_fleet(CLI::App& app) {
  auto args = std::make_shared<FleetArgs>();
  auto* cmd = app.add_subcommand("fleet", "Score many units' feature files with one fitted health indicator, one row per unit (threads or MPI ranks), resumable");
  cmd->add_option("--model", args->model, "indicator JSON with \"columns\" (phm reproduce's gmm_indicator.json, phm gmm fit)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "folder: design.json, points/, results.csv, times.csv; rerun to resume")->required();
  cmd->add_option("--hi-h", args->hi_h, "healthy reference HI_H: adds the Normalized-RUL (Eq. 5), with --hi-f");
  cmd->add_option("--hi-f", args->hi_f, "failure reference HI_F = HI_H + k sigma_H (Eq. 6)");
  cmd->add_option("units", args->units, "one feature table per unit (CSV, .npy, ...)")->required()->check(CLI::ExistingFile);
  add_executor_options(cmd, *args);
  cmd->callback([args, cmd] { run_fleet(*args, *cmd); });
}

void setup(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  auto* cmd = app.add_subcommand("sweep", "Run the pipeline over a design of parameter points (threads or MPI ranks), resumable");
  cmd->add_option("--config", args->config, "sweep design JSON (format phm.sweep, docs/sweep.md)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "sweep folder: design.json, points/, results.csv, times.csv; rerun to resume")->required();
  add_executor_options(cmd, *args);
  cmd->callback([args, cmd] { run(*args, *cmd); });
}

}  // namespace

PHM_CLI_COMMAND(sweep, 95, setup)
PHM_CLI_COMMAND(fleet, 96, setup_fleet)
