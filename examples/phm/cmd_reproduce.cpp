// `phm reproduce`: the whole paper, from physics to prognostics, into one report folder.
//
//   phm reproduce                                         # the reference scenario (docs/reference_scenario.md) -> out/paper
//   phm reproduce --config examples/configs/paper.json --out out/paper
//   phm reproduce --signal my.csv --column accel --label-column phase --healthy ok,new --fs 2000 --out out/mine
//   phm reproduce --print-config > my.json                # every parameter, to edit
//
// The report folder is written next to its final place and swapped into it only when
// complete; an existing folder is replaced only if phm made it (docs/error_handling.md).
#include "command.hpp"
#include "report.hpp"

#include <phm/io.hpp>
#include <phm/pipeline.hpp>

#include <filesystem>
#include <iostream>
#include <sstream>

namespace {

namespace fs = std::filesystem;

struct ReproduceArgs {
  std::string config, out = "out/paper", signal, column = "alpha", label_column = "mode", healthy;
  double fs = 1000, skip = 0;
  unsigned threads = 0;
  bool quiet = false, no_lstm = false, print_config = false;
};

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

void run(const ReproduceArgs& a, const CLI::App& cmd) {
  auto config = a.config.empty() ? phm::pipeline::paper_config()
                                 : phm::io::read_json(a.config, [](const auto& doc) { return phm::pipeline::config_from_json(doc); });
  for (const char* flag : {"--column", "--label-column", "--healthy", "--fs", "--skip-seconds"})
    PHM_CHECK(a.signal.empty() == false || cmd.count(flag) == 0, flag, "only applies with --signal");
  if (!a.signal.empty()) {
    phm::pipeline::SignalInput in;
    in.csv = a.signal;
    in.column = a.column;
    in.label_column = a.label_column;
    in.healthy_labels = split_list(a.healthy);
    PHM_CHECK(!in.healthy_labels.empty(), "--healthy", "name the healthy labels of --signal (comma separated)");
    in.sample_rate = a.fs;
    in.skip_seconds = a.skip;
    config.input = in;
  }
  if (cmd.count("--threads")) config.threads = a.threads;
  if (a.no_lstm) config.run_lstm = false;
  if (a.print_config) {
    std::cout << phm::pipeline::config_to_json(config).dump(2) << '\n';
    return;
  }

  // The report folder is one output of the command's set (main.cpp): staged next to --out before
  // the run (a refused --out costs nothing) and swapped into place at commit; only an empty
  // folder or one phm made is ever replaced.
  const fs::path out = a.out;
  phm::io::OutputSet single;
  phm::io::OutputSet& outputs = phm::io::OutputSet::current() ? *phm::io::OutputSet::current() : single;
  const fs::path staging = outputs.add_folder(out);
  const phm::cli::Progress progress(a.quiet);
  const phm::cli::Stopwatch clock;
  const auto results = phm::pipeline::run(config, [&](std::string_view stage, std::size_t done, std::size_t total) {
    progress(stage, done, total);
  });

  const phm::cli::Stopwatch report_clock;
  const auto files = phm::cli::write_report(results, staging);
  if (&outputs == &single) single.commit();
  if (!a.quiet) {
    progress.stage_done("report", report_clock.seconds());
    std::cerr << "phm reproduce: " << files.size() << " files in " << out.string() << " (report.md); total "
              << clock.seconds() << " s\n";
  }
}

void setup(CLI::App& app) {
  auto args = std::make_shared<ReproduceArgs>();
  auto* cmd = app.add_subcommand("reproduce",
                                 "Run the paper end to end (simulation, features, GMM-NLL, CWT-LSTM) and write a report");
  cmd->add_option("--config", args->config, "pipeline configuration JSON (format phm.pipeline); default: the reference scenario (docs/reference_scenario.md)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", args->out, "report folder (replaced when complete; only an empty folder or one phm made)")->capture_default_str();
  cmd->add_option("--signal", args->signal, "use this recorded signal CSV instead of the simulator")->check(CLI::ExistingFile);
  cmd->add_option("--column", args->column, "signal column of --signal")->capture_default_str();
  cmd->add_option("--label-column", args->label_column, "segment label column of --signal")->capture_default_str();
  cmd->add_option("--healthy", args->healthy, "comma-separated labels of the healthy segments of --signal");
  cmd->add_option("--fs", args->fs, "sampling rate of --signal [Hz]")->capture_default_str()->check(phm::cli::positive_number());
  cmd->add_option("--skip-seconds", args->skip, "dropped at the start of every segment of --signal [s]")
      ->check(phm::cli::non_negative_number());
  cmd->add_option("--threads", args->threads, "worker threads (0 = all cores); results do not depend on it");
  cmd->add_flag("--no-lstm", args->no_lstm, "stop after the health indicator (skip the LSTM training)");
  cmd->add_flag("--print-config", args->print_config, "print the effective configuration as JSON and exit");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress on stderr");
  cmd->callback([args, cmd] { run(*args, *cmd); });
}

}  // namespace

PHM_CLI_COMMAND(reproduce, 90, setup)
