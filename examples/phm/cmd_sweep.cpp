// `phm sweep`: a parameter sweep over the pipeline (docs/sweep.md), on threads or MPI ranks.
//
//   phm sweep --config sweep.json --out out/sweep               # threads of this machine
//   phm sweep --config sweep.json --out out/sweep --threads 1
//   mpirun -np 8 phm sweep --config sweep.json --out out/sweep  # rank 0 writes, every rank computes
//
// Every finished point is saved at once in DIR/points/; the same command on the same --out
// continues a killed sweep. results.csv is the same bytes for any thread or rank count.
#include "command.hpp"

#include <phm/io.hpp>
#include <phm/sweep.hpp>
#ifdef PHM_HAVE_MPI
#include <phm/sweep/mpi.hpp>
#endif

#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <memory>

namespace {

struct SweepArgs {
  std::string config, out, mpi = "auto";
  unsigned threads = 0;
  bool quiet = false;
};

/// "[sweep] 12/64 points, 1.9 s per point, about 52 s left" (rewritten in place on a terminal).
class SweepProgress {
 public:
  explicit SweepProgress(bool quiet) : quiet_(quiet) {}
  void operator()(std::size_t done, std::size_t total) {
    if (quiet_) return;
    if (first_ == npos) first_ = done;  // resumed points cost nothing this run
    const double elapsed = clock_.seconds();
    const std::size_t run = done - first_;
    std::fprintf(stderr, "[sweep] %zu/%zu points", done, total);
    if (run > 0 && done < total)
      std::fprintf(stderr, ", about %.0f s left", elapsed / static_cast<double>(run) * static_cast<double>(total - done));
    std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  static constexpr std::size_t npos = static_cast<std::size_t>(-1);
  bool quiet_;
  std::size_t first_ = npos;
  phm::cli::Stopwatch clock_;
};

template <class Executor>
void sweep_with(const phm::sweep::Design& design, const SweepArgs& a, Executor& executor) {
  const bool quiet = a.quiet || !executor.writes();
  SweepProgress progress(quiet);
  phm::sweep::SweepOptions options;
  options.progress = [&](std::string_view, std::size_t done, std::size_t total) { progress(done, total); };
  const phm::cli::Stopwatch clock;
  const auto summary = phm::sweep::run_sweep(design, a.out, executor, options);
  if (!executor.writes()) return;
  if (!quiet)
    std::cerr << "phm sweep: " << summary.points << " points (" << summary.resumed << " resumed, " << summary.computed
              << " run, " << summary.failed.size() << " failed) in " << clock.seconds() << " s; "
              << (std::filesystem::path(a.out) / "results.csv").string() << '\n';
  if (!summary.failed.empty()) {
    const auto& f = summary.failed.front();
    phm::detail::raise<phm::runtime_error>("sweep: point ", f.index, " failed: ", f.error, " (", summary.failed.size(),
                                           " of ", summary.points, " points failed; the finished ones are kept in ",
                                           a.out, ", rerun the same command to retry the failed ones)");
  }
}

#ifdef PHM_HAVE_MPI
constexpr bool built_with_mpi = true;
#else
constexpr bool built_with_mpi = false;
#endif

bool launched_by_mpi() {
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE"})
    if (std::getenv(name)) return true;
  return false;
}

void run(const SweepArgs& a, const CLI::App& cmd) {
  const auto design = phm::io::read_json(a.config, [](const auto& doc) { return phm::sweep::design_from_json(doc); });
  const bool use_mpi = a.mpi == "on" || (a.mpi == "auto" && launched_by_mpi());
  if (!use_mpi) {
    phm::sweep::ThreadExecutor executor(a.threads);
    sweep_with(design, a, executor);
    return;
  }
  PHM_CHECK(built_with_mpi, "--mpi", "this phm was built without MPI (see phm --version); run without mpirun, on threads");
#ifdef PHM_HAVE_MPI
  // Under MPI every rank computes one point at a time; --threads adds worker threads on rank 0 only.
  phm::sweep::MpiExecutor executor(nullptr, nullptr, cmd.count("--threads") ? a.threads : 1u);
  sweep_with(design, a, executor);
#else
  (void)cmd;
#endif
}

void setup(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  auto* cmd = app.add_subcommand("sweep", "Run the pipeline over a design of parameter points (threads or MPI ranks), resumable");
  cmd->add_option("--config", args->config, "sweep design JSON (format phm.sweep, docs/sweep.md)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "sweep folder: design.json, points/, results.csv, times.csv; rerun to resume")->required();
  cmd->add_option("--threads", args->threads,
                  "points run at once (0 = all cores); under MPI: extra worker threads on rank 0 (default 1)");
  cmd->add_option("--mpi", args->mpi, "auto: MPI when started by mpirun/srun; on; off")
      ->check(CLI::IsMember({"auto", "on", "off"}))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "no progress on stderr");
  cmd->callback([args, cmd] { run(*args, *cmd); });
}

}  // namespace

PHM_CLI_COMMAND(sweep, 95, setup)
