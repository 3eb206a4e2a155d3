// Subcommand registry of the `phm` tool, plus the few helpers every subcommand shares.
//
// A subcommand is a function that adds itself to the CLI11 app:
//
//   void setup_simulate(CLI::App& app) {
//     auto* cmd = app.add_subcommand("simulate", "...");
//     ... options ...
//     cmd->callback([=] { ... });   // throw on bad input; main prints one line
//   }
//   PHM_CLI_COMMAND(simulate, 10, setup_simulate)   // 10 = position in --help
#ifndef PHM_EXAMPLES_PHM_COMMAND_HPP
#define PHM_EXAMPLES_PHM_COMMAND_HPP

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace phm::cli {

using Setup = void (*)(CLI::App&);

struct Command {
  std::string name;
  int order;
  Setup setup;
};

std::vector<Command>& registry();
int register_command(std::string name, int order, Setup setup);

/// Progress line on stderr ("[stage] done/total"), rewritten in place on a terminal.
/// Silent when `quiet`. The library never prints: the tool does it through this.
class Progress {
 public:
  explicit Progress(bool quiet = false) : quiet_(quiet) {}
  void operator()(std::string_view stage, std::size_t done, std::size_t total) const;
  /// A finished stage with its wall time in seconds.
  void stage_done(std::string_view stage, double seconds) const;

 private:
  bool quiet_;
};

/// Option checks with short messages (CLI::PositiveNumber prints DBL_MAX with 309 digits).
CLI::Validator positive_number();
CLI::Validator non_negative_number();

/// Wall-clock stopwatch in seconds.
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  [[nodiscard]] double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace phm::cli

#define PHM_CLI_CONCAT2(a, b) a##b
#define PHM_CLI_CONCAT(a, b) PHM_CLI_CONCAT2(a, b)
#define PHM_CLI_COMMAND(name, order, setup)                                           \
  namespace {                                                                         \
  [[maybe_unused]] const int PHM_CLI_CONCAT(phm_cli_registered_, name) =              \
      ::phm::cli::register_command(#name, order, setup);                              \
  }

#endif  // PHM_EXAMPLES_PHM_COMMAND_HPP
