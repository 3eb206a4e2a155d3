// report.md, figures and artifacts of `phm reproduce` (see report.hpp).
#include "report.hpp"

#include "../common/gnuplot.hpp"

#include <phm/io.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <sstream>

namespace phm::cli {

namespace fs = std::filesystem;
using pipeline::ModeResult;
using pipeline::Results;

namespace {

std::string fixed(double v, int digits = 4) {
  if (std::isnan(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string percent(double v) { return fixed(100.0 * v, 1) + " %"; }

std::vector<double> to_std(const Eigen::Ref<const Vector>& v) { return {v.data(), v.data() + v.size()}; }

/// The most severe mode: the last one of the table (M9 in the paper).
const ModeResult& severe_mode(const Results& r) { return r.modes.back(); }

class Markdown {
 public:
  void line(const std::string& s = {}) { out_ << s << '\n'; }
  void table(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows) {
    std::string h = "|", sep = "|";
    for (const auto& c : header) {
      h += " " + c + " |";
      sep += "---|";
    }
    line(h);
    line(sep);
    for (const auto& row : rows) {
      std::string s = "|";
      for (const auto& c : row) s += " " + c + " |";
      line(s);
    }
    line();
  }
  [[nodiscard]] std::string str() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

struct Writer {
  fs::path dir;
  std::vector<std::string> written;
  std::vector<std::string> missing_figures;
  std::string plot_error;

  void text(const std::string& name, const std::string& content) {
    io::write_file_atomic(dir / name, content);
    written.push_back(name);
  }
  void csv(const std::string& name, const io::Table& t) { text(name, io::format_csv(t)); }
  void json(const std::string& name, const nlohmann::json& j) { text(name, j.dump(2) + "\n"); }
  /// Returns the markdown image line, or a note when the figure could not be drawn.
  std::string figure(const std::string& name, const std::vector<plot::Panel>& panels, const std::string& caption,
                     int panel_height = 420) {
    std::string error;
    if (plot::render_png(panels, dir / name, 1000, panel_height, &error)) {
      written.push_back(name);
      return "![" + caption + "](" + name + ")\n\n*" + caption + "*";
    }
    missing_figures.push_back(name);
    plot_error = error;
    return "*(" + caption + ": not drawn — " + error + ")*";
  }
};

/// The primary indicator's columns cite the paper's equations; the others name the indicator.
std::vector<std::string> mode_header(const Results& r) {
  std::vector<std::string> h{"mode", "healthy", "windows"};
  for (std::size_t i = 0; i < r.indicators.size(); ++i) {
    const bool primary = i == Results::primary;
    h.push_back(primary ? "median HI (Eq. 4)" : "median HI (" + r.indicators[i].label + ")");
    h.push_back(primary ? "Normalized-RUL (Eq. 5)" : "Normalized-RUL (" + r.indicators[i].label + ")");
  }
  h.push_back("D^2 above threshold");
  return h;
}

std::vector<std::vector<std::string>> mode_rows(const Results& r) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& m : r.modes) {
    std::vector<std::string> row{m.name, m.healthy ? "yes" : "no", std::to_string(m.features.rows())};
    for (const auto& track : m.indicators) {
      row.push_back(fixed(track.median_hi, 3));
      row.push_back(fixed(track.mode_rul, 3));
    }
    row.push_back(percent(m.mahalanobis_exceedance));
    rows.push_back(std::move(row));
  }
  return rows;
}

/// Whether mode k of n gets a tic label or a legend entry: all of up to 12 modes, else every
/// ceil(n / 12)-th and the last, so that 50 segments of a user's recording stay readable.
bool labelled(std::size_t k, std::size_t n) {
  const std::size_t step = (n + 11) / 12;
  return n <= 12 || k % step == 0 || k + 1 == n;
}

/// A legend entry for mode k (empty = none, see labelled()).
std::string legend_name(const Results& r, std::size_t k) { return labelled(k, r.modes.size()) ? r.modes[k].name : ""; }

/// gnuplot xtics naming mode k at x = k (thinned by labelled()).
std::string mode_tics(const Results& r) {
  std::string tics = "set xtics (";
  bool first = true;
  for (std::size_t k = 0; k < r.modes.size(); ++k) {
    if (!labelled(k, r.modes.size())) continue;
    tics += (first ? "" : ", ") + plot::detail::quote(r.modes[k].name) + " " + std::to_string(k);  // names from data
    first = false;
  }
  return tics + ")";
}

/// The signal's name in titles and labels: the user's column, or the simulated load acceleration.
std::string signal_title(const Results& r) {
  return r.config.input ? "Signal '" + r.config.input->column + "'" : std::string("Load angular acceleration");
}

std::vector<plot::Panel> fig3(const Results& r) {
  std::vector<plot::Panel> panels;
  const ModeResult* chosen[2] = {&r.modes.front(), &severe_mode(r)};
  for (const ModeResult* m : chosen) {
    const Index n = std::min<Index>(m->t.size(), 1200);  // three drive periods at 1 kHz
    plot::Figure f;
    f.title = signal_title(r) + ", " + m->name + (m->healthy ? " (healthy)" : "");
    f.xlabel = "t [s]";
    f.ylabel = r.config.input ? r.config.input->column : std::string("alpha [rad/s^2]");  // a user's units are not known
    f.series.push_back({m->name, to_std(m->t.head(n)), to_std(m->alpha.head(n)), "lines lw 1"});
    panels.push_back(f);
  }
  return panels;
}

std::vector<plot::Panel> fig4(const Results& r) {
  plot::Figure f;
  f.title = "PCA of the standardised features (PCs fitted on the healthy windows)";
  f.xlabel = "PC1";
  f.ylabel = "PC2";
  for (std::size_t k = 0; k < r.modes.size(); ++k) {
    const auto& m = r.modes[k];
    if (m.pca_scores.cols() < 2) continue;
    f.series.push_back({legend_name(r, k), to_std(m.pca_scores.col(0)), to_std(m.pca_scores.col(1)),
                        m.healthy ? "points pt 7 ps 0.5" : "points pt 6 ps 0.5"});
  }
  return {f};
}

std::vector<plot::Panel> fig5(const Results& r) {
  plot::Figure f;
  f.title = "Healthy windows and their " + fixed(100 * r.config.features.mahalanobis_level, 0) +
            " % Mahalanobis ellipse (one Gaussian, PC1-PC2)";
  f.xlabel = "PC1";
  f.ylabel = "PC2";
  std::vector<double> x, y;
  for (const auto& m : r.modes) {
    if (!m.healthy || m.pca_scores.cols() < 2) continue;
    const auto a = to_std(m.pca_scores.col(0)), b = to_std(m.pca_scores.col(1));
    x.insert(x.end(), a.begin(), a.end());
    y.insert(y.end(), b.begin(), b.end());
  }
  f.series.push_back({"healthy windows", x, y, "points pt 7 ps 0.5 lc rgb 'black'"});
  if (r.pca_gaussian.dimension() == 2) {
    const Matrix e = r.pca_gaussian.ellipse(r.config.features.mahalanobis_level, 181);
    f.series.push_back({"Mahalanobis ellipse", to_std(e.col(0)), to_std(e.col(1)), "lines lw 2 lc rgb 'red'"});
  }
  return {f};
}

std::vector<plot::Panel> fig6(const Results& r) {
  const auto& fit = r.indicators[Results::primary];
  double lo = INFINITY;
  for (const auto& m : r.modes) lo = std::min(lo, m.indicators[Results::primary].hi.minCoeff());
  plot::Figure f;
  f.title = "GMM-NLL health indicator per window (shifted: HI - min HI + 1, log scale)";
  f.xlabel = "mode";
  f.ylabel = "HI - min HI + 1";
  f.log_y = true;
  std::vector<double> mx, my;
  for (std::size_t k = 0; k < r.modes.size(); ++k) {
    const auto& m = r.modes[k];
    std::vector<double> x, y;
    const auto& track = m.indicators[Results::primary];
    for (Index i = 0; i < track.hi.size(); ++i) {
      x.push_back(static_cast<double>(k) + 0.3 * (static_cast<double>(i % 21) / 20.0 - 0.5));  // deterministic jitter
      y.push_back(track.hi[i] - lo + 1);
    }
    f.series.push_back({legend_name(r, k), x, y, "points pt 7 ps 0.3"});
    mx.push_back(static_cast<double>(k));
    my.push_back(track.median_hi - lo + 1);
  }
  f.series.push_back({"median (Eq. 4)", mx, my, "linespoints lw 2 pt 5 lc rgb 'black'"});
  const double n = static_cast<double>(r.modes.size());
  f.series.push_back({"HI_H", {-0.5, n - 0.5}, {fit.reference.hi_h - lo + 1, fit.reference.hi_h - lo + 1}, "lines dt 2 lc rgb 'blue'"});
  f.series.push_back({"HI_F = HI_H + k sigma_H", {-0.5, n - 0.5}, {fit.reference.hi_f - lo + 1, fit.reference.hi_f - lo + 1}, "lines dt 2 lc rgb 'red'"});
  f.extra = mode_tics(r);
  return {f};
}

std::vector<plot::Panel> fig7(const Results& r) {
  plot::Figure f;
  f.title = "Normalized-RUL per mode (Eq. 5 of the mode median)";
  f.xlabel = "mode";
  f.ylabel = "Normalized-RUL";
  static const char* colors[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"};
  const auto bars = static_cast<double>(r.indicators.size());
  const double width = 0.7 / bars;
  for (std::size_t i = 0; i < r.indicators.size(); ++i) {
    std::vector<double> x, y;
    for (std::size_t k = 0; k < r.modes.size(); ++k) {
      x.push_back(static_cast<double>(k) + (static_cast<double>(i) - (bars - 1) / 2) * width);
      y.push_back(r.modes[k].indicators[i].mode_rul);
    }
    f.series.push_back({r.indicators[i].label, x, y, std::string("boxes lc rgb '") + colors[i % 4] + "'"});
  }
  f.extra = mode_tics(r) + "\nset boxwidth " + fixed(width, 3) + "\nset yrange [0:1.05]";
  return {f};
}

std::vector<plot::Panel> fig8(const Results& r) {
  plot::Figure f;
  f.title = "CWT-LSTM: predicted and target Normalized-RUL, modes in order (test part: filled points)";
  f.xlabel = "time across modes [s] (each mode's kept signal, one after another)";
  f.ylabel = "Normalized-RUL";
  std::vector<double> xt, yt, xp, yp, xs, ys;
  double offset = 0;
  const double dt_window = pipeline::window_hop_seconds(r);
  std::string tics = "set xtics (";
  for (std::size_t k = 0; k < r.modes.size(); ++k) {
    const auto& m = r.modes[k];
    for (Index i = 0; i < m.sequence_target.size(); ++i) {
      const double x = offset + m.sequence_start[i] * dt_window;
      xt.push_back(x);
      yt.push_back(m.sequence_target[i]);
      xp.push_back(x);
      yp.push_back(m.sequence_prediction[i]);
      if (m.sequence_split[static_cast<std::size_t>(i)] == 2) {
        xs.push_back(x);
        ys.push_back(m.sequence_prediction[i]);
      }
    }
    const double span = static_cast<double>(m.frames.rows()) * dt_window;
    if (labelled(k, r.modes.size()))
      tics += (tics.back() == '(' ? "" : ", ") + plot::detail::quote(m.name) + " " + fixed(offset + span / 2, 2);  // names from data
    offset += span;
  }
  f.series.push_back({"target (median of per-window Eq. 5)", xt, yt, "lines lw 2 lc rgb 'black'"});
  f.series.push_back({"prediction", xp, yp, "lines lc rgb '#1f77b4'"});
  f.series.push_back({"prediction (test)", xs, ys, "points pt 7 ps 0.4 lc rgb '#d62728'"});
  f.extra = tics + ")\nset yrange [-0.05:1.05]";
  plot::Figure h;
  h.title = "Training history (MSE)";
  h.xlabel = "epoch";
  h.ylabel = "loss";
  h.log_y = true;
  std::vector<double> e, tr, va;
  for (const auto& rep : r.history) {
    e.push_back(static_cast<double>(rep.epoch));
    tr.push_back(rep.train_loss);
    va.push_back(rep.validation_loss);
  }
  h.series.push_back({"train", e, tr, "linespoints pt 7 ps 0.5"});
  h.series.push_back({"validation", e, va, "linespoints pt 7 ps 0.5"});
  return {f, h};
}

std::vector<plot::Panel> fig_bic(const Results& r) {
  plot::Figure f;
  f.title = "BIC of the GMM on the healthy windows";
  f.xlabel = "components K";
  f.ylabel = "BIC";
  std::vector<double> k, b;
  for (const auto& c : r.selection.candidates)
    if (c.ok) {
      k.push_back(static_cast<double>(c.n_components));
      b.push_back(c.bic);
    }
  f.series.push_back({"BIC", k, b, "linespoints pt 7"});
  const auto& best = r.selection.candidates[r.selection.best];
  f.series.push_back({"chosen", {static_cast<double>(best.n_components)}, {best.bic}, "points pt 6 ps 3 lc rgb 'red'"});
  return {f};
}

std::vector<plot::Panel> fig_frames(const Results& r) {
  std::vector<plot::Panel> panels;
  const ModeResult* chosen[2] = {&r.modes.front(), &severe_mode(r)};
  const double dt = pipeline::window_hop_seconds(r);
  for (const ModeResult* m : chosen) {
    plot::Heatmap h;
    h.title = "CWT frames, mean of log(1 + |W|) per window, " + m->name;
    h.xlabel = "window start [s after the transient]";
    h.ylabel = "frequency [Hz]";
    h.log_y = true;
    for (Index i = 0; i < m->frames.rows(); ++i) h.x.push_back(static_cast<double>(i) * dt);
    h.y = to_std(r.frequencies);
    h.z = m->frames.transpose();
    panels.push_back(h);
  }
  return panels;
}

/// The data files of the report folder (tables and reloadable model files, pipeline::artifacts).
void write_artifacts(const Results& r, Writer& w) {
  w.json("config.json", pipeline::config_to_json(r.config));
  w.csv("signals.csv", pipeline::signals_table(r));
  w.csv("features.csv", pipeline::features_table(r));
  w.csv("mode_table.csv", pipeline::mode_table(r));
  w.csv("bic.csv", pipeline::bic_table(r));
  for (const auto& file : pipeline::model_files(r)) w.json(file.name, file.document);
  if (r.lstm_trained) {
    w.csv("predictions.csv", pipeline::predictions_table(r));
    w.csv("training_history.csv", pipeline::history_table(r));
  }
  w.json("timings.json", pipeline::timings_json(r));
}

/// Title and the paper's claims checked against this run (pipeline::check_claims).
void report_claims(Markdown& md, const Results& r) {
  md.line("# phm reproduce — report");
  md.line();
  md.line("Kim, Park, Chun & Lee, *Physics-Aided RUL Prediction of Pick-and-Place Robotic Arm Using Dynamic "
          "Simulation and GMM-Based Health Indicator*, reproduced end to end by `phm` " +
          std::string(version_string()) + ". Configuration: [config.json](config.json).");
  md.line();
  md.line("## Paper claims against this run");
  md.line();
  if (r.config.input) {  // the claims are about the paper's simulated robot, not a user's recording
    md.line("Not checked: the paper's claims concern its simulated robot (modes M0-M9); this run analyses the "
            "user's recording `" + r.config.input->csv + "`.");
    md.line();
  } else {
    std::vector<std::vector<std::string>> rows;
    for (const auto& c : pipeline::check_claims(r))
      rows.push_back({c.claim, c.measured, c.reproduced ? "**reproduced**" : "**not reproduced**", c.reason});
    md.table({"paper", "measured here", "verdict", "reason / caveat"}, rows);
  }

}

/// §3: the simulated (or recorded) signals and the integrator statistics, Fig. 3.
void report_simulation(Markdown& md, Writer& w, const Results& r) {
  md.line(r.config.input ? "## Input signal" : "## §3 Simulation");
  md.line();
  if (r.config.input) {
    md.line("Input: the user's signal `" + r.config.input->csv + "`, column `" + r.config.input->column +
            "`, segments from column `" + r.config.input->label_column + "` at " + fixed(pipeline::sample_rate(r), 1) + " Hz.");
  } else {
    const auto& sc = r.config.simulation.scenario;
    md.line("Each mode: " + fixed(sc.duration, 1) + " s simulated at " + fixed(sc.sample_rate, 0) + " Hz, the first " +
            fixed(sc.transient, 2) + " s dropped, white noise of sigma " + fixed(sc.alpha_noise, 3) +
            " rad/s^2 on alpha (seed " + std::to_string(sc.seed) + ").");
  }
  md.line();
  {
    std::vector<std::vector<std::string>> rows;
    for (const auto& m : r.modes) {
      std::vector<std::string> row{m.name, m.healthy ? "yes" : "no", std::to_string(m.alpha.size())};
      if (m.integration) {
        row.push_back(std::to_string(m.integration->steps));
        row.push_back(std::to_string(m.integration->events));
        row.push_back(std::to_string(m.integration->time_events));
      } else {
        row.insert(row.end(), {"-", "-", "-"});
      }
      row.push_back(fixed(m.alpha.cwiseAbs().maxCoeff(), 3));
      rows.push_back(row);
    }
    md.table({"mode", "healthy", "samples kept", "integrator steps", "friction events", "drive kinks",
              r.config.input ? "max |" + r.config.input->column + "|" : std::string("max |alpha| [rad/s^2]")},
             rows);
  }
  md.line(w.figure("fig3_acceleration.png", fig3(r),
                   (r.config.input ? "Fig. 3 — " + signal_title(r) : std::string("Fig. 3 — angular acceleration")) + ", healthy (" + r.modes.front().name + ") and most severe (" +
                       severe_mode(r).name + ")",
                   320));
  md.line();

}

/// §4: features, PCA (Fig. 4), the Mahalanobis baseline (Fig. 5).
void report_features(Markdown& md, Writer& w, const Results& r) {
  const auto& best = r.selection.candidates[r.selection.best];
  md.line("## §4 Features, PCA and the Mahalanobis baseline");
  md.line();
  md.line(std::to_string(r.feature_names.size()) + " features per window of " +
          std::to_string(r.config.features.windows.length) + " samples (hop " +
          std::to_string(r.config.features.windows.hop) + "), standardised with the healthy windows' statistics.");
  md.line();
  {
    std::string evr;
    const auto& ratio = r.pca.explained_variance_ratio();
    for (Index i = 0; i < std::min<Index>(4, ratio.size()); ++i) evr += (i ? ", " : "") + percent(ratio[i]);
    md.line("PCA explained variance ratios (first components): " + evr + ".");
  }
  md.line();
  md.line(w.figure("fig4_pca.png", fig4(r), "Fig. 4 — PCA scatter of healthy (filled) and degraded (open) windows"));
  md.line();
  md.line(w.figure("fig5_mahalanobis.png", fig5(r), "Fig. 5 — healthy windows and the 95 % Mahalanobis ellipse"));
  md.line();
  md.line("Mahalanobis threshold chi2(" + std::to_string(r.feature_names.size()) + ", " +
          fixed(r.config.features.mahalanobis_level, 2) + ") = " + fixed(r.mahalanobis_threshold, 3) +
          "; false alarms on held-out healthy windows (last " + percent(r.config.features.holdout_fraction) +
          " of every healthy mode, model fitted on the rest): **" + percent(r.mahalanobis_false_alarm) +
          "** (nominal " + percent(1 - r.config.features.mahalanobis_level) + "; in-sample " +
          percent(r.mahalanobis_false_alarm_in_sample) + "). Number of clusters BIC prefers for the healthy set: **" +
          std::to_string(best.n_components) + "**.");
  md.line();

}

/// §5: the mixture selected by BIC, the references (Eq. 6), Fig. 6 and 7, indicator quality.
void report_health(Markdown& md, Writer& w, const Results& r) {
  const auto& best = r.selection.candidates[r.selection.best];
  md.line("## §5 GMM-NLL health indicator and Normalized-RUL");
  md.line();
  md.line("GMM: " + std::string(gmm::to_string(best.covariance_type)) + " covariances, K = " +
          std::to_string(best.n_components) + " chosen by BIC over K = " + std::to_string(r.config.health.gmm.k_min) +
          ".." + std::to_string(r.config.health.gmm.k_max) + " (" + std::to_string(r.config.health.gmm.fit.n_init) +
          " restarts, reg_covar " + fixed(r.config.health.gmm.fit.reg_covar, 7) + ", EM " +
          std::string(gmm::to_string(r.selection.best_fit.status)) + " after " +
          std::to_string(r.selection.best_fit.n_iter) + " iterations).");
  md.line();
  {
    std::vector<std::vector<std::string>> rows;
    for (const auto& c : r.selection.candidates)
      rows.push_back({std::to_string(c.n_components), c.ok ? fixed(c.bic, 2) : "n/a", c.ok ? fixed(c.aic, 2) : "n/a",
                      c.ok ? fixed(c.lower_bound, 4) : c.error});
    md.table({"K", "BIC", "AIC", "mean log-likelihood"}, rows);
  }
  md.line(w.figure("fig_bic.png", fig_bic(r), "BIC curve of the healthy-set GMM", 320));
  md.line();
  {
    std::string refs;
    for (const auto& fit : r.indicators)
      refs += (refs.empty() ? "" : "; ") + fit.label + " HI_H = " + fixed(fit.reference.hi_h, 4) + ", sigma_H = " +
              fixed(fit.reference.sigma_h, 4) + ", HI_F = HI_H + " + fixed(fit.reference.k, 1) +
              " sigma_H = " + fixed(fit.reference.hi_f, 4);
    md.line("References (Eq. 6): " + refs + ".");
  }
  md.line();
  md.table(mode_header(r), mode_rows(r));
  md.line(w.figure("fig6_hi.png", fig6(r), "Fig. 6 — GMM-NLL health indicator per window and mode"));
  md.line();
  md.line(w.figure("fig7_rul.png", fig7(r), "Fig. 7 — Normalized-RUL per mode", 360));
  md.line();
  md.line("Health-indicator quality (window trajectories across the modes in table order; AUC of each degraded mode "
          "against the healthy windows):");
  md.line();
  {
    std::vector<std::vector<std::string>> rows;
    for (const auto& fit : r.indicators) {
      const auto& q = fit.quality;
      rows.push_back({fit.label,
                                      fixed(q.monotonicity, 3),
                                      fixed(q.trendability, 3),
                                      fixed(q.prognosability, 3),
                                      fixed(q.median_monotonicity, 3),
                                      fixed(q.mean_auc, 3),
                                      fixed(q.min_auc, 3)});
    }
    md.table({"indicator", "monotonicity", "trendability", "prognosability", "mode-median monotonicity", "mean AUC",
              "min AUC"},
             rows);
  }

}

/// §6: the CWT frames and the LSTM's predictions (Fig. 8).
void report_prognostics(Markdown& md, Writer& w, const Results& r) {
  md.line("## §6 CWT-LSTM Normalized-RUL regression");
  md.line();
  md.line("CWT: " + r.config.prognostics.cwt.wavelet.name() + " wavelet, " +
          (r.config.prognostics.cwt.normalization == cwt::Normalization::l1 ? "L1" : "L2") + " normalization, " +
          std::to_string(r.frequencies.size()) + " scales from " + fixed(r.config.prognostics.fmin, 1) + " to " +
          fixed(r.config.prognostics.fmax, 1) + " Hz (" + fixed(r.config.prognostics.voices, 0) +
          " voices per octave), over each mode's whole kept signal; one frame per window = mean of log(1 + |W|).");
  md.line();
  md.line(w.figure("fig_frames.png", fig_frames(r), "Scalogram frames, healthy and most severe mode", 360));
  md.line();
  if (r.lstm_trained) {
    const auto& p = r.config.prognostics;
    md.line("LSTM: " + std::to_string(p.model.num_layers) + " layer(s) of " + std::to_string(p.model.hidden_size) +
            " units, sigmoid output, MSE, Adam lr " + fixed(p.train.adam.learning_rate, 5) + ", batch " +
            std::to_string(p.train.batch_size) + ", " + std::to_string(r.history.size()) + " epochs run (best " +
            std::to_string(r.training.best_epoch) + ", patience " + std::to_string(p.train.patience) + "), " +
            (p.single_precision ? "float" : "double") + ". Sequences of " + std::to_string(p.sequences.length) +
            " frames (stride " + std::to_string(p.sequences.stride) + "): " + std::to_string(r.train_sequences) +
            " train, " + std::to_string(r.validation_sequences) + " validation, " + std::to_string(r.test_sequences) +
            " test (chronological within every mode).");
    md.line();
    md.line("**Test RMSE = " + fixed(r.test_rmse, 4) + ", test MAE = " + fixed(r.test_mae, 4) + "**.");
    md.line();
    std::vector<std::vector<std::string>> rows;
    for (const auto& m : r.modes)
      rows.push_back({m.name, fixed(m.indicators[Results::primary].mode_rul, 3), fixed(health::median(m.sequence_target), 3),
                      fixed(m.median_prediction, 3), fixed(m.median_test_prediction, 3)});
    md.table({"mode", "§5 Normalized-RUL (mode median)", "median sequence target", "median prediction (all)",
              "median prediction (test)"},
             rows);
    md.line(w.figure("fig8_lstm.png", fig8(r), "Fig. 8 — predicted vs target Normalized-RUL over time", 380));
    md.line();
  } else {
    md.line("The LSTM stage was disabled (`lstm.enabled = false`).");
    md.line();
  }

}

/// Stage run times and the list of written files.
void report_times_and_files(Markdown& md, const Writer& w, const Results& r) {
  md.line("## Run times");
  md.line();
  md.table({"stage", "wall time [s]"}, {{"§3 simulation / input", fixed(r.times.simulate, 3)},
                                        {"§4 features, PCA, Mahalanobis", fixed(r.times.features, 3)},
                                        {"§5 GMM (BIC) and health indicators", fixed(r.times.gmm_health, 3)},
                                        {"§6 CWT frames", fixed(r.times.cwt, 3)},
                                        {"§6 LSTM training and prediction", fixed(r.times.lstm, 3)},
                                        {"pipeline total (without this report)", fixed(r.times.total, 3)}});
  if (!w.missing_figures.empty()) {
    md.line("Figures not drawn: " + std::to_string(w.missing_figures.size()) + " (" + w.plot_error + ").");
    md.line();
  }
  md.line("## Files");
  md.line();
  for (const auto& f : w.written) md.line("- [" + f + "](" + f + ")");
}

}  // namespace

std::vector<std::string> write_report(const Results& r, const fs::path& out_dir) {
  fs::create_directories(out_dir);
  Writer w{out_dir, {}, {}, {}};
  write_artifacts(r, w);
  Markdown md;
  report_claims(md, r);
  report_simulation(md, w, r);
  report_features(md, w, r);
  report_health(md, w, r);
  report_prognostics(md, w, r);
  report_times_and_files(md, w, r);
  w.text("report.md", md.str());
  return w.written;
}

}  // namespace phm::cli
