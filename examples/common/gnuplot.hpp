// Figures for the examples and the `phm` tool, drawn by gnuplot (Debian: gnuplot-nox).
//
// Not part of the library: phm itself never writes files it was not asked to, never
// prints and never starts programs. This helper writes a gnuplot script with the data
// inlined, runs gnuplot on it, and moves the PNG into place only when gnuplot succeeded
// (so a failed plot never leaves a truncated image).
#ifndef PHM_EXAMPLES_COMMON_GNUPLOT_HPP
#define PHM_EXAMPLES_COMMON_GNUPLOT_HPP

#include <phm/core.hpp>
#include <phm/io.hpp>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <spawn.h>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <variant>
#include <vector>

extern char** environ;

namespace phm::plot {

/// One curve or point cloud. `style` is any gnuplot "with" clause: "lines", "points pt 7 ps 0.4",
/// "linespoints", "boxes", "dots", "yerrorbars", ...
struct Series {
  std::string title;
  std::vector<double> x;
  std::vector<double> y;
  std::string style = "lines";
};

/// An x–y panel with any number of series.
struct Figure {
  std::string title;
  std::string xlabel;
  std::string ylabel;
  std::vector<Series> series;
  bool log_y = false;
  std::string extra;  ///< raw gnuplot commands for this panel (ranges, keys, xtics ...)
};

/// A colour map z(y, x): z has one row per y value and one column per x value.
struct Heatmap {
  std::string title;
  std::string xlabel;
  std::string ylabel;
  std::vector<double> x;
  std::vector<double> y;
  Matrix z;
  bool log_y = false;
  std::string extra;
};

using Panel = std::variant<Figure, Heatmap>;

namespace detail {

// A gnuplot string literal for text that may come from data (mode names, labels, paths).
// Single quotes: gnuplot does no backslash processing and no `command` substitution inside
// them (it does inside double quotes); a quote is doubled, a line break would end the command.
inline std::string quote(const std::string& s) {
  std::string out = "'";
  for (const char c : s) {
    if (c == '\'') out.push_back('\'');
    out.push_back(c == '\n' || c == '\r' ? ' ' : c);
  }
  return out + "'";
}

inline void labels(std::string& gp, const std::string& title, const std::string& xl, const std::string& yl, bool log_y,
                   const std::string& extra) {
  // Every panel starts from the same settings: one panel's `extra` must not leak into the next.
  gp += "set xtics autofreq\nset ytics autofreq\nset autoscale\nunset logscale\nset boxwidth\n"
        "set key outside right top\n";
  gp += "set title " + quote(title) + "\nset xlabel " + quote(xl) + "\nset ylabel " + quote(yl) + "\n";
  gp += log_y ? "set logscale y\n" : "unset logscale y\n";
  gp += extra + "\n";
}

inline void emit(std::string& gp, const Figure& f, std::size_t panel) {
  for (std::size_t s = 0; s < f.series.size(); ++s) {
    const auto& series = f.series[s];
    PHM_CHECK(series.x.size() == series.y.size(), "phm::plot", "series '", series.title, "' has ", series.x.size(),
              " x values but ", series.y.size(), " y values");
    gp += "$p" + std::to_string(panel) + "s" + std::to_string(s) + " << EOD\n";
    for (std::size_t i = 0; i < series.x.size(); ++i)
      gp += io::format_number(series.x[i]) + " " + io::format_number(series.y[i]) + "\n";
    gp += "EOD\n";
  }
  labels(gp, f.title, f.xlabel, f.ylabel, f.log_y, f.extra);
  gp += "unset view\nset style fill solid 0.5\n";
  if (f.series.empty()) {
    gp += "plot NaN notitle\n";
    return;
  }
  gp += "plot ";
  for (std::size_t s = 0; s < f.series.size(); ++s) {
    if (s) gp += ", ";
    gp += "$p" + std::to_string(panel) + "s" + std::to_string(s) + " using 1:2 with " + f.series[s].style +
          " title " + quote(f.series[s].title);
  }
  gp += "\n";
}

inline void emit(std::string& gp, const Heatmap& h, std::size_t panel) {
  PHM_CHECK(h.z.rows() == static_cast<Index>(h.y.size()) && h.z.cols() == static_cast<Index>(h.x.size()), "phm::plot",
            "heatmap '", h.title, "': z is ", h.z.rows(), " x ", h.z.cols(), " but the axes have ", h.y.size(), " y and ",
            h.x.size(), " x values");
  const std::string name = "$p" + std::to_string(panel) + "h";
  gp += name + " << EOD\n";
  for (std::size_t j = 0; j < h.x.size(); ++j) {
    for (std::size_t i = 0; i < h.y.size(); ++i)
      gp += io::format_number(h.x[j]) + " " + io::format_number(h.y[i]) + " " +
            io::format_number(h.z(static_cast<Index>(i), static_cast<Index>(j))) + "\n";
    gp += "\n";
  }
  gp += "EOD\n";
  labels(gp, h.title, h.xlabel, h.ylabel, h.log_y, h.extra);
  gp += "set view map\nset autoscale xfix\nset autoscale yfix\nset palette rgbformulae 21,22,23\n";
  gp += "splot " + name + " using 1:2:3 with pm3d notitle\nunset view\nunset pm3d\nset autoscale\n";
}

}  // namespace detail

/// Process id of the gnuplot being waited for (0: none), for the tool's interrupt handler.
inline std::atomic<int>& running_child() {
  static std::atomic<int> pid{0};
  return pid;
}

/// Run `gnuplot script` with stderr into `log`; "" on success, else the reason. Started with
/// posix_spawn (not std::system, which ignores SIGINT while it waits) and with the default signal
/// mask and dispositions, so Ctrl-C reaches it; a gnuplot killed by a signal is a failure.
inline std::string run_gnuplot(const std::string& script, const std::string& log) {
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDERR_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&files, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (const int s : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) sigaddset(&defaults, s);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  std::string program = "gnuplot";
  char* argv[] = {program.data(), const_cast<char*>(script.c_str()), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "gnuplot", &files, &attr, argv, environ);
  posix_spawn_file_actions_destroy(&files);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) return std::string("cannot start gnuplot: ") + std::strerror(rc);
  running_child().store(pid);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  running_child().store(0);
  if (WIFSIGNALED(status)) return "gnuplot was stopped by signal " + std::to_string(WTERMSIG(status));
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0) return "gnuplot exited with status " + std::to_string(WEXITSTATUS(status));
  return {};
}

/// True if a gnuplot executable is on PATH (searched here; no shell is started).
inline bool gnuplot_available() {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t colon = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, colon - start);
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0) return true;
    start = colon + 1;
  }
  return false;
}

/**
 * @brief Draw `panels` stacked vertically into one PNG at `path`.
 * @return false with a reason in `*error` when gnuplot is missing or fails; `path` is then untouched.
 * @throws phm::invalid_argument on inconsistent series lengths.
 */
inline bool render_png(const std::vector<Panel>& panels, const std::filesystem::path& path, int width = 1000,
                       int panel_height = 420, std::string* error = nullptr) {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (panels.empty()) return fail("nothing to plot");
  if (!gnuplot_available()) return fail("gnuplot not found (Debian package gnuplot-nox)");
  const auto tmp_png = std::filesystem::path(path.string() + ".tmp.png");
  const auto script = std::filesystem::path(path.string() + ".gp");
  // noenhanced: text from data stays literal ("Ball_007" would print 007 as a subscript).
  std::string gp = "set terminal pngcairo noenhanced size " + std::to_string(width) + "," +
                   std::to_string(panel_height * static_cast<int>(panels.size())) + " font 'Sans,10'\n";
  gp += "set output " + detail::quote(tmp_png.string()) + "\nset grid\nset key outside right top\n";
  gp += "set multiplot layout " + std::to_string(panels.size()) + ",1\n";
  for (std::size_t p = 0; p < panels.size(); ++p)
    std::visit([&](const auto& panel) { detail::emit(gp, panel, p); }, panels[p]);
  gp += "unset multiplot\nset output\n";
  io::write_file_atomic(script, gp);
  const std::string failure = run_gnuplot(script.string(), script.string() + ".log");
  std::error_code ignored;
  if (!failure.empty()) {
    // Keep the reason, not the debris: the message carries gnuplot's last error line.
    std::string log;
    try {
      log = io::read_file(script.string() + ".log");
    } catch (const std::exception&) {
    }
    while (!log.empty() && (log.back() == '\n' || log.back() == ' ')) log.pop_back();
    const auto last_line = log.substr(log.find_last_of('\n') == std::string::npos ? 0 : log.find_last_of('\n') + 1);
    std::filesystem::remove(tmp_png, ignored);
    std::filesystem::remove(script, ignored);
    std::filesystem::remove(script.string() + ".log", ignored);
    return fail(failure + (last_line.empty() ? std::string() : ": " + last_line));
  }
  if (!std::filesystem::exists(tmp_png, ignored)) {  // exit 0 without a figure: a failure, not a crash
    std::filesystem::remove(script, ignored);
    std::filesystem::remove(script.string() + ".log", ignored);
    return fail("gnuplot exited without writing the figure");
  }
  std::filesystem::rename(tmp_png, path);
  std::filesystem::remove(script, ignored);
  std::filesystem::remove(script.string() + ".log", ignored);
  return true;
}

}  // namespace phm::plot

#endif  // PHM_EXAMPLES_COMMON_GNUPLOT_HPP
