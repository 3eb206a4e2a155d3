// `phm simulate`: run the drivetrain model (phm::dynamics) for one mode or every mode of a
// table and write the sampled signals as CSV (header t,phi,omega,alpha,...).
//
//   phm simulate --mode M7 --duration 20 --fs 1000 --noise 0.05 --seed 42 --out sim.csv
//   phm simulate --all --out all_modes.csv            # one file, a trailing "mode" column
//   phm simulate --all --out-dir sim/                 # sim/M0.csv ... sim/M9.csv
//   phm simulate --modes my_modes.json --mode wear --out wear.csv
//   phm simulate --config examples/configs/paper.json --all --out-dir sim/
//   phm simulate --model examples/msl/LossyGearDemo1.json --out lossy.csv   # a component model file
#include "command.hpp"

#include <phm/dynamics.hpp>
#include <phm/io.hpp>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace {

struct SimulateArgs {
  std::string config, modes_file, mode, out, out_dir, stats, model;
  bool all = false, quiet = false, exact_columns = false;
  double duration = 0, fs = 0, transient = 0, noise = 0, jitter = 0;
  std::uint64_t seed = 0;
  unsigned threads = 0;
};

/// `--model file.json`: a "phm.dynamics.model" component model (docs/dynamics.md §10); columns t
/// and the file's "outputs" (all result columns when it has none); --duration/--fs override its
/// experiment.
void run_model(const SimulateArgs& a, const CLI::App& cmd) {
  namespace rot = phm::dynamics::rotational;
  for (const char* other : {"--config", "--modes", "--mode", "--all", "--out-dir", "--transient", "--noise", "--seed",
                            "--threads", "--jitter", "--stats"})
    if (cmd.count(other)) throw phm::invalid_argument(std::string("simulate: ") + other + " does not apply to --model");
  if (a.out.empty()) throw phm::invalid_argument("simulate: --model needs --out FILE.csv");
  rot::ModelFile file = phm::io::read_json(a.model, [&](const auto& doc) { return rot::model_from_json(doc, a.model); });
  if (cmd.count("--duration")) file.options.duration = a.duration;
  if (cmd.count("--fs")) file.options.sample_rate = a.fs;
  const rot::Result r = rot::simulate(file.build(), file.options);
  if (r.status != phm::dynamics::Status::ok)
    throw phm::runtime_error("simulate: " + a.model + ": integration ended with status " +
                             std::string(phm::dynamics::to_string(r.status)) + "; no output written");
  phm::io::Table table;
  table.add_column("t", r.t);
  for (const std::string& name : file.outputs.empty() ? r.names : file.outputs) table.add_column(name, r.column(name));
  phm::io::write_csv(a.out, table);
}

namespace dyn = phm::dynamics;

/// The configuration (--config, --modes) with the command-line overrides of the scenario.
dyn::Config simulate_config(const SimulateArgs& a, const CLI::App& cmd) {
  dyn::Config cfg;
  if (!a.config.empty()) cfg = phm::io::read_json(a.config, [](const auto& doc) { return dyn::config_from_json(doc); });
  if (!a.modes_file.empty())
    cfg.modes = phm::io::read_json(a.modes_file, [&](const auto& doc) { return dyn::modes_from_json(doc, a.modes_file); });
  dyn::ScenarioOptions& so = cfg.scenario;
  if (cmd.count("--duration")) so.duration = a.duration;
  if (cmd.count("--fs")) so.sample_rate = a.fs;
  if (cmd.count("--transient")) so.transient = a.transient;
  if (cmd.count("--noise")) so.alpha_noise = a.noise;
  if (cmd.count("--seed")) so.seed = a.seed;
  if (cmd.count("--threads")) so.threads = a.threads;
  if (cmd.count("--jitter")) so.friction_jitter = a.jitter;
  dyn::validate(so, "simulate");
  return cfg;
}

/// Simulate the selected mode (or every mode, in parallel); a failed integration is an error.
std::vector<dyn::ModeRecord> simulate_selected(const SimulateArgs& a, const dyn::Config& cfg) {
  const dyn::ScenarioOptions& so = cfg.scenario;
  std::vector<dyn::Mode> selected;
  std::vector<std::size_t> indices;  // seed streams follow the position in the full table
  if (a.all) {
    selected = cfg.modes;
  } else {
    selected.push_back(dyn::find_mode(cfg.modes, a.mode));
  }
  // Before anything is simulated: the records, their tables and the CSV text, about 500 bytes
  // per sample (docs/error_handling.md, "Limits").
  const double samples = so.duration * so.sample_rate * static_cast<double>(selected.size());
  phm::check_memory(samples * 500.0, "simulating " + phm::io::format_number(samples) + " samples",
                    "use a shorter --duration, a lower --fs or fewer modes");
  const phm::cli::Progress progress(a.quiet);
  const phm::cli::Stopwatch watch;
  std::vector<dyn::ModeRecord> records;
  if (a.all) {
    records = dyn::run_scenario(cfg.drivetrain, selected, so, progress);
  } else {
    std::size_t index = 0;
    while (cfg.modes[index].name != a.mode) ++index;
    records.push_back(dyn::simulate_mode(cfg.drivetrain, selected[0], index, so));
  }
  for (const auto& r : records)
    if (r.stats.status != dyn::Status::ok)
      throw phm::runtime_error("simulate: mode " + r.name + ": integration ended with status " +
                               std::string(dyn::to_string(r.stats.status)) + " at t = " +
                               phm::io::format_number(r.stats.end_time) + " s; no output written");
  progress.stage_done("simulate", watch.seconds());

  return records;
}

/// --out-dir (one file per mode) or --out (one file; several modes get a trailing "mode" column).
void write_records(const SimulateArgs& a, const std::vector<dyn::ModeRecord>& records) {
  if (!a.out_dir.empty()) {
    std::filesystem::create_directories(a.out_dir);
    for (const auto& r : records)  // mode names come from data: never a path of their own
      phm::io::write_csv(std::filesystem::path(a.out_dir) / (phm::io::safe_file_name(r.name) + ".csv"),
                         phm::dynamics::to_table(r));
  } else if (records.size() == 1) {
    phm::io::write_csv(a.out, phm::dynamics::to_table(records[0]));
  } else {
    // One file: the modes one after another, with a trailing text column "mode".
    phm::Index rows = 0;
    for (const auto& r : records) rows += r.t.size();
    const auto first = phm::dynamics::to_table(records[0]);
    phm::Matrix all(rows, static_cast<phm::Index>(first.cols()));
    std::vector<std::string> names;
    names.reserve(static_cast<std::size_t>(rows));
    phm::Index row = 0;
    for (const auto& r : records) {
      const auto t = phm::dynamics::to_table(r);
      all.middleRows(row, r.t.size()) = t.matrix(t.names());
      row += r.t.size();
      for (phm::Index i = 0; i < r.t.size(); ++i) names.push_back(r.name);
    }
    phm::io::Table table;
    table.add_columns(first.names(), all);
    table.add_column("mode", std::move(names));
    phm::io::write_csv(a.out, table);
  }
}

/// --stats: the integration statistics of every mode.
void write_stats(const SimulateArgs& a, const dyn::ScenarioOptions& so, const std::vector<dyn::ModeRecord>& records) {
  if (!a.stats.empty()) {
    nlohmann::json s = nlohmann::json::array();
    for (const auto& r : records)
      s.push_back({{"mode", r.name},
                   {"healthy", r.healthy},
                   {"status", std::string(dyn::to_string(r.stats.status))},
                   {"steps", r.stats.steps},
                   {"events", r.stats.events},
                   {"time_events", r.stats.time_events},
                   {"rhs_evaluations", r.stats.rhs_evaluations},
                   {"samples", r.t.size()}});
    phm::io::write_json(a.stats, {{"format", "phm.simulate_stats"}, {"version", 1},
                                  {"scenario", dyn::scenario_to_json(so)}, {"modes", s}});
  }
}

void run(const SimulateArgs& a, const CLI::App& cmd) {
  if (!a.model.empty()) return run_model(a, cmd);
  const dyn::Config cfg = simulate_config(a, cmd);
  if (a.all == !a.mode.empty())
    throw phm::invalid_argument("simulate: give exactly one of --mode NAME and --all");
  if (a.out.empty() == a.out_dir.empty())
    throw phm::invalid_argument("simulate: give exactly one of --out FILE.csv and --out-dir DIR");
  if (!a.out_dir.empty() && !a.all)
    throw phm::invalid_argument("simulate: --out-dir needs --all (use --out for one mode)");

  const std::vector<dyn::ModeRecord> records = simulate_selected(a, cfg);
  write_records(a, records);
  write_stats(a, cfg.scenario, records);
}

void setup_simulate(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  auto* cmd = app.add_subcommand("simulate",
                                 "Simulate the drivetrain (paper §3) for one mode or a whole mode table; write CSV "
                                 "t,phi,omega,alpha,... (load side; alpha with seeded noise, alpha_clean without).");
  cmd->add_option("--config", args->config, "JSON configuration; its \"drivetrain\", \"modes\", \"scenario\" keys are used")
      ->check(CLI::ExistingFile);
  cmd->add_option("--modes", args->modes_file, "JSON mode table (an array or a phm.modes document); default Table 2")
      ->check(CLI::ExistingFile);
  cmd->add_option("--model", args->model, "component model file (format phm.dynamics.model); writes t and its outputs");
  cmd->add_option("--mode", args->mode, "name of the mode to simulate (e.g. M7)");
  cmd->add_flag("--all", args->all, "simulate every mode of the table (in parallel)");
  cmd->add_option("--duration", args->duration, "simulated time per mode [s] (default 20)");
  cmd->add_option("--fs", args->fs, "sample rate [Hz] (default 1000)");
  cmd->add_option("--transient", args->transient, "start-up time dropped [s] (default 1)");
  cmd->add_option("--noise", args->noise, "sigma of the white noise on alpha [rad/s^2] (default 1; 0 = exact model)");
  cmd->add_option("--seed", args->seed, "random seed (default 42)");
  cmd->add_option("--threads", args->threads, "worker threads (default 0 = all cores)");
  cmd->add_option("--jitter", args->jitter, "relative per-cycle jitter of the bearing torque (default 0)");
  cmd->add_option("--out", args->out, "output CSV file");
  cmd->add_option("--out-dir", args->out_dir, "output folder: one <mode>.csv per mode (with --all)");
  cmd->add_option("--stats", args->stats, "also write integration statistics as JSON");
  cmd->add_flag("--quiet,-q", args->quiet, "no progress on stderr");
  cmd->callback([args, cmd] { run(*args, *cmd); });
}

}  // namespace

PHM_CLI_COMMAND(simulate, 10, setup_simulate)
