// phm — command line front end of the library. Subcommands register themselves
// (command.hpp); this file only parses, dispatches and turns errors into one line.
#include "command.hpp"

#include "../common/gnuplot.hpp"

#include <phm/core.hpp>
#include <phm/io.hpp>
#include <phm/io/backends.hpp>
#include <phm/sweep/mpi_module.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <functional>
#include <iostream>
#include <new>
#include <pthread.h>
#include <thread>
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

CLI::Validator positive_number() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        double x = 0;
        const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
        return r.ec == std::errc() && x > 0 ? std::string() : "must be positive, got '" + s.substr(0, 40) + "'";
      },
      "POSITIVE");
}

CLI::Validator non_negative_number() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        double x = 0;
        const auto r = std::from_chars(s.data(), s.data() + s.size(), x);
        return r.ec == std::errc() && x >= 0 ? std::string() : "must be >= 0, got '" + s.substr(0, 40) + "'";
      },
      "NONNEGATIVE");
}

}  // namespace phm::cli

namespace {

// Every numeric option is read strictly, whole text or nothing (docs/error_handling.md):
// CLI11 alone wraps "-1" to 2^64-1 for unsigned options, saturates 2^64 and 1e23, and keeps
// inf/nan. One validator per option type, attached to every option of every subcommand.
std::string strict_number_error(const std::string& type, const std::string& s) {
  const std::string shown = "'" + (s.size() > 40 ? s.substr(0, 40) + "..." : s) + "'";
  const char* begin = s.data();
  const char* end = begin + s.size();
  if (type == "UINT") {
    std::uint64_t v = 0;
    const auto r = std::from_chars(begin, end, v);
    if (r.ec == std::errc::result_out_of_range) return "must be at most 18446744073709551615, got " + shown;
    if (r.ec != std::errc() || r.ptr != end) return "must be a non-negative integer, got " + shown;
  } else if (type == "INT") {
    std::int64_t v = 0;
    const auto r = std::from_chars(begin, end, v);
    if (r.ec == std::errc::result_out_of_range) return "must be an integer in [-2^63, 2^63), got " + shown;
    if (r.ec != std::errc() || r.ptr != end) return "must be an integer, got " + shown;
  } else {
    double v = 0;
    const auto r = std::from_chars(begin, end, v);
    if (r.ec == std::errc::result_out_of_range) return "is outside the range of a double, got " + shown;
    if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v)) return "must be a finite number, got " + shown;
  }
  return {};
}

void strict_numbers(CLI::App& app) {
  for (CLI::Option* option : app.get_options()) {
    const std::string type = option->get_type_name();
    if (type != "UINT" && type != "INT" && type != "FLOAT") continue;
    option->check(CLI::Validator([type](std::string& s) { return strict_number_error(type, s); }, ""));
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) strict_numbers(*sub);
}

// One line on stderr, whatever the message holds.
void print_error(std::string_view message) {
  std::string line(message.substr(0, 2000));
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  std::cerr << "phm: error: " << line << '\n';
}

// SIGINT/SIGTERM/SIGHUP are blocked in every thread and taken by this one, which may then do
// ordinary work: remove every staged output, stop a running gnuplot, exit 128 + signal.
void install_interrupt_handler() {
  static sigset_t signals;
  sigemptyset(&signals);
  for (const int s : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction old {};
    // A signal ignored on entry stays ignored (nohup, background jobs of a script).
    if (sigaction(s, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    sigaddset(&signals, s);
  }
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  std::thread([] {
    int sig = 0;
    if (sigwait(&signals, &sig) != 0) return;
    phm::io::discard_all_outputs();
    if (const int child = phm::plot::running_child().load(); child > 0) ::kill(child, SIGTERM);
    const char* name = sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "SIGHUP";
    const std::string line = std::string("phm: error: interrupted by ") + name + "; no output was written\n";
    [[maybe_unused]] const auto n = ::write(STDERR_FILENO, line.data(), line.size());
    ::_exit(128 + sig);
  }).detach();
}

// `phm --version`: the version, the MPI module, and each format backend with its library and file.
std::string version_text() {
  std::string version = std::string("phm ") + phm::version_string();
  // phm sweep across ranks (docs/sweep.md): the MPI module, loaded here as a run on MPI would.
  const phm::sweep::MpiModuleStatus mpi = phm::sweep::mpi_module_status();
  version += "\nMPI: ";
  version += mpi.loaded ? mpi.module + " (" + mpi.library + ") from " + mpi.file.parent_path().string() +
                              ": phm sweep runs across mpirun ranks"
                        : "not available, phm sweep runs on threads only: " + mpi.failure;
  for (const auto& b : phm::io::backend_status()) {
    version += "\n" + b.formats + ": ";
    version += b.loaded ? b.module + " (" + b.library + ") from " + b.file.parent_path().string()
                        : "not available: " + b.failure;
  }
  return version;
}

}  // namespace

int main(int argc, char** argv) {
  install_interrupt_handler();
  CLI::App app{"phm — physics-aided prognostics and health management for servo-driven robot joints.\n"
               "Run `phm <command> --help` for the options of a command.",
               "phm"};
  // Computed only when asked: it loads every format backend (docs/io.md, "Backends").
  app.set_version_flag("--version", std::function<std::string()>(version_text));
  app.require_subcommand(0, 1);
  auto commands = phm::cli::registry();
  std::sort(commands.begin(), commands.end(), [](const auto& a, const auto& b) { return a.order < b.order; });
  for (const auto& command : commands) command.setup(app);
  strict_numbers(app);

  // Every file a command writes is staged in this set and committed only when the command
  // succeeded: all outputs or none (phm::io::OutputSet, docs/error_handling.md).
  phm::io::OutputSet outputs;
  try {
    {
      const phm::io::OutputSet::Scope scope(outputs);
      app.parse(argc, argv);
    }
    if (app.get_subcommands().empty()) {
      std::cout << app.help();
      return argc > 1 ? 2 : 0;
    }
    std::cout.flush();
    outputs.commit();
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    print_error(e.what());
    return 2;
  } catch (const nlohmann::json::exception& e) {
    print_error(phm::io::json_error_message(e));
    return 1;
  } catch (const std::bad_alloc&) {
    print_error("out of memory (a limit of docs/error_handling.md was not enough to catch this request)");
    return 1;
  } catch (const std::exception& e) {
    print_error(e.what());
    return 1;
  }
  return 0;
}
