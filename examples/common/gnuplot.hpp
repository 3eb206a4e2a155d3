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

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <variant>
#include <vector>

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

inline std::string quote(const std::string& s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') out.push_back('\\');
    out.push_back(c);
  }
  return out + "\"";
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

/// True if a gnuplot executable is on PATH.
inline bool gnuplot_available() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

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
  std::string gp = "set terminal pngcairo size " + std::to_string(width) + "," +
                   std::to_string(panel_height * static_cast<int>(panels.size())) + " font 'Sans,10'\n";
  gp += "set output " + detail::quote(tmp_png.string()) + "\nset grid\nset key outside right top\n";
  gp += "set multiplot layout " + std::to_string(panels.size()) + ",1\n";
  for (std::size_t p = 0; p < panels.size(); ++p)
    std::visit([&](const auto& panel) { detail::emit(gp, panel, p); }, panels[p]);
  gp += "unset multiplot\nset output\n";
  io::write_file_atomic(script, gp);
  const std::string command = "gnuplot " + detail::quote(script.string()) + " 2>" +
                              detail::quote(script.string() + ".log");
  const int rc = std::system(command.c_str());
  std::error_code ignored;
  if (rc != 0) {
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
    return fail("gnuplot failed: " + last_line);
  }
  std::filesystem::rename(tmp_png, path);
  std::filesystem::remove(script, ignored);
  std::filesystem::remove(script.string() + ".log", ignored);
  return true;
}

}  // namespace phm::plot

#endif  // PHM_EXAMPLES_COMMON_GNUPLOT_HPP
