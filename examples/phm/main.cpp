// phm — command line front end of the library. Subcommands register themselves
// (command.hpp); this file only parses, dispatches and turns errors into one line.
#include "command.hpp"

#include <phm/core.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <iostream>
#include <unistd.h>

namespace phm::cli {

std::vector<Command>& registry() {
  static std::vector<Command> commands;
  return commands;
}

int register_command(std::string name, int order, Setup setup) {
  registry().push_back({std::move(name), order, setup});
  return static_cast<int>(registry().size());
}

void Progress::operator()(std::string_view stage, std::size_t done, std::size_t total) const {
  if (quiet_) return;
  static const bool tty = ::isatty(STDERR_FILENO) != 0;
  if (tty) {
    std::fprintf(stderr, "\r[%.*s] %zu/%zu", static_cast<int>(stage.size()), stage.data(), done, total);
    if (done == total) std::fputc('\n', stderr);
  } else if (done == total) {
    std::fprintf(stderr, "[%.*s] %zu/%zu\n", static_cast<int>(stage.size()), stage.data(), done, total);
  }
  std::fflush(stderr);
}

void Progress::stage_done(std::string_view stage, double seconds) const {
  if (quiet_) return;
  std::fprintf(stderr, "[%.*s] done in %.3f s\n", static_cast<int>(stage.size()), stage.data(), seconds);
}

}  // namespace phm::cli

int main(int argc, char** argv) {
  CLI::App app{"phm — physics-aided prognostics and health management for servo-driven robot joints.\n"
               "Run `phm <command> --help` for the options of a command.",
               "phm"};
  app.set_version_flag("--version", std::string("phm ") + phm::version_string());
  app.require_subcommand(0, 1);
  auto commands = phm::cli::registry();
  std::sort(commands.begin(), commands.end(), [](const auto& a, const auto& b) { return a.order < b.order; });
  for (const auto& command : commands) command.setup(app);

  try {
    app.parse(argc, argv);
    if (app.get_subcommands().empty()) {
      std::cout << app.help();
      return argc > 1 ? 2 : 0;
    }
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "phm: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
