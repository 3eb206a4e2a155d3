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

/// Spearman rank correlation of y against 0, 1, 2, ... (ties get average ranks).
double spearman_with_index(const std::vector<double>& y) {
  const std::size_t n = y.size();
  if (n < 2) return 0.0;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return y[a] < y[b]; });
  std::vector<double> rank(n);
  for (std::size_t i = 0; i < n;) {
    std::size_t j = i;
    while (j + 1 < n && y[order[j + 1]] == y[order[i]]) ++j;
    for (std::size_t k = i; k <= j; ++k) rank[order[k]] = 0.5 * static_cast<double>(i + j);
    i = j + 1;
  }
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += static_cast<double>(i);
    my += rank[i];
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = static_cast<double>(i) - mx, dy = rank[i] - my;
    sxy += dx * dy;
    sxx += dx * dx;
    syy += dy * dy;
  }
  return syy > 0 ? sxy / std::sqrt(sxx * syy) : 0.0;
}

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

std::vector<std::vector<std::string>> mode_rows(const Results& r) {
  std::vector<std::vector<std::string>> rows;
  for (const auto& m : r.modes)
    rows.push_back({m.name, m.healthy ? "yes" : "no", std::to_string(m.hi_gmm.size()), fixed(m.median_hi_gmm, 3),
                    fixed(m.mode_rul_gmm, 3), fixed(m.median_hi_mahalanobis, 3), fixed(m.mode_rul_mahalanobis, 3),
                    percent(m.mahalanobis_exceedance)});
  return rows;
}

io::Table mode_table_csv(const Results& r) {
  io::Table t;
  std::vector<std::string> names, healthy;
  const auto n = static_cast<Index>(r.modes.size());
  Vector windows(n), hi(n), rul(n), d2(n), rul_m(n), exceed(n), pred(n), pred_test(n), target(n);
  for (Index k = 0; k < n; ++k) {
    const auto& m = r.modes[static_cast<std::size_t>(k)];
    names.push_back(m.name);
    healthy.push_back(m.healthy ? "true" : "false");
    windows[k] = static_cast<double>(m.hi_gmm.size());
    hi[k] = m.median_hi_gmm;
    rul[k] = m.mode_rul_gmm;
    d2[k] = m.median_hi_mahalanobis;
    rul_m[k] = m.mode_rul_mahalanobis;
    exceed[k] = m.mahalanobis_exceedance;
    pred[k] = r.lstm_trained ? m.median_prediction : std::nan("");
    pred_test[k] = r.lstm_trained ? m.median_test_prediction : std::nan("");
    target[k] = m.sequence_target.size() ? health::median(m.sequence_target) : std::nan("");
  }
  t.add_column("mode", names);
  t.add_column("healthy", healthy);
  t.add_column("windows", windows);
  t.add_column("median_hi_gmm", hi);
  t.add_column("normalized_rul_gmm", rul);
  t.add_column("median_d2", d2);
  t.add_column("normalized_rul_mahalanobis", rul_m);
  t.add_column("mahalanobis_exceedance", exceed);
  t.add_column("median_target", target);
  t.add_column("median_prediction", pred);
  t.add_column("median_test_prediction", pred_test);
  return t;
}

/// Sampling rate of the signals [Hz] and the time between window starts [s].
double sample_rate(const Results& r) {
  return r.config.input ? r.config.input->sample_rate : r.config.simulation.scenario.sample_rate;
}
double window_hop_seconds(const Results& r) { return static_cast<double>(r.config.features.windows.hop) / sample_rate(r); }

/// gnuplot xtics naming mode k at x = k.
std::string mode_tics(const Results& r) {
  std::string tics = "set xtics (";
  for (std::size_t k = 0; k < r.modes.size(); ++k)
    tics += (k ? ", " : "") + plot::detail::quote(r.modes[k].name) + " " + std::to_string(k);  // names from data
  return tics + ")";
}

std::vector<plot::Panel> fig3(const Results& r) {
  std::vector<plot::Panel> panels;
  const ModeResult* chosen[2] = {&r.modes.front(), &severe_mode(r)};
  for (const ModeResult* m : chosen) {
    const Index n = std::min<Index>(m->t.size(), 1200);  // three drive periods at 1 kHz
    plot::Figure f;
    f.title = "Load angular acceleration, " + m->name + (m->healthy ? " (healthy)" : "");
    f.xlabel = "t [s]";
    f.ylabel = "alpha [rad/s^2]";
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
  for (const auto& m : r.modes) {
    if (m.pca_scores.cols() < 2) continue;
    f.series.push_back({m.name, to_std(m.pca_scores.col(0)), to_std(m.pca_scores.col(1)),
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
  double lo = INFINITY;
  for (const auto& m : r.modes) lo = std::min(lo, m.hi_gmm.minCoeff());
  plot::Figure f;
  f.title = "GMM-NLL health indicator per window (shifted: HI - min HI + 1, log scale)";
  f.xlabel = "mode";
  f.ylabel = "HI - min HI + 1";
  f.log_y = true;
  std::vector<double> mx, my;
  for (std::size_t k = 0; k < r.modes.size(); ++k) {
    const auto& m = r.modes[k];
    std::vector<double> x, y;
    for (Index i = 0; i < m.hi_gmm.size(); ++i) {
      x.push_back(static_cast<double>(k) + 0.3 * (static_cast<double>(i % 21) / 20.0 - 0.5));  // deterministic jitter
      y.push_back(m.hi_gmm[i] - lo + 1);
    }
    f.series.push_back({m.name, x, y, "points pt 7 ps 0.3"});
    mx.push_back(static_cast<double>(k));
    my.push_back(m.median_hi_gmm - lo + 1);
  }
  f.series.push_back({"median (Eq. 4)", mx, my, "linespoints lw 2 pt 5 lc rgb 'black'"});
  const double n = static_cast<double>(r.modes.size());
  f.series.push_back({"HI_H", {-0.5, n - 0.5}, {r.reference_gmm.hi_h - lo + 1, r.reference_gmm.hi_h - lo + 1}, "lines dt 2 lc rgb 'blue'"});
  f.series.push_back({"HI_F = HI_H + k sigma_H", {-0.5, n - 0.5}, {r.reference_gmm.hi_f - lo + 1, r.reference_gmm.hi_f - lo + 1}, "lines dt 2 lc rgb 'red'"});
  f.extra = mode_tics(r);
  return {f};
}

std::vector<plot::Panel> fig7(const Results& r) {
  plot::Figure f;
  f.title = "Normalized-RUL per mode (Eq. 5 of the mode median)";
  f.xlabel = "mode";
  f.ylabel = "Normalized-RUL";
  std::vector<double> x1, y1, x2, y2;
  for (std::size_t k = 0; k < r.modes.size(); ++k) {
    x1.push_back(static_cast<double>(k) - 0.18);
    y1.push_back(r.modes[k].mode_rul_gmm);
    x2.push_back(static_cast<double>(k) + 0.18);
    y2.push_back(r.modes[k].mode_rul_mahalanobis);
  }
  f.series.push_back({"GMM-NLL", x1, y1, "boxes lc rgb '#1f77b4'"});
  f.series.push_back({"Mahalanobis D^2", x2, y2, "boxes lc rgb '#ff7f0e'"});
  f.extra = mode_tics(r) + "\nset boxwidth 0.35\nset yrange [0:1.05]";
  return {f};
}

std::vector<plot::Panel> fig8(const Results& r) {
  plot::Figure f;
  f.title = "CWT-LSTM: predicted and target Normalized-RUL, modes in order (test part: filled points)";
  f.xlabel = "time across modes [s] (each mode's kept signal, one after another)";
  f.ylabel = "Normalized-RUL";
  std::vector<double> xt, yt, xp, yp, xs, ys;
  double offset = 0;
  const double dt_window = window_hop_seconds(r);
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
    tics += (k ? ", " : "") + plot::detail::quote(m.name) + " " + fixed(offset + span / 2, 2);  // names from data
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
  const double dt = window_hop_seconds(r);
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

}  // namespace

std::vector<ClaimCheck> check_claims(const Results& r) {
  std::vector<ClaimCheck> out;
  // 1. HI increases with degradation.
  {
    double healthy_max = -INFINITY;
    std::vector<double> medians;
    for (const auto& m : r.modes) {
      medians.push_back(m.median_hi_gmm);
      if (m.healthy) healthy_max = std::max(healthy_max, m.median_hi_gmm);
    }
    int above = 0, degraded = 0;
    for (const auto& m : r.modes)
      if (!m.healthy) {
        ++degraded;
        above += m.median_hi_gmm > healthy_max ? 1 : 0;
      }
    const double rho = spearman_with_index(medians);
    ClaimCheck c;
    c.claim = "The GMM-NLL health indicator increases with degradation across the modes (Fig. 6).";
    c.measured = std::to_string(above) + " of " + std::to_string(degraded) +
                 " degraded modes have a median HI above every healthy mode's; Spearman rank correlation of the mode "
                 "medians with the mode order = " +
                 fixed(rho, 3) + "; mode-median monotonicity = " + fixed(r.quality_gmm.median_monotonicity, 3) + ".";
    c.reproduced = degraded > 0 && above == degraded && rho > 0.7;
    if (!c.reproduced)
      c.reason = "the ordering is not strict: the table's modes are not ordered by one severity parameter (M5 has a "
                 "smaller bearing torque than M4, for example), and modes whose parameters differ little from the "
                 "healthy ones are not separated by the noise level of the reference scenario.";
    else if (r.quality_gmm.median_monotonicity < 1)
      c.reason = "the trend is not strictly monotone from mode to mode: the modes are ordered by the paper's table, "
                 "not by a single severity parameter.";
    out.push_back(c);
  }
  // 2. Mahalanobis is unreliable under multi-modality.
  {
    const auto& best = r.selection.candidates[r.selection.best];
    const double nominal = 1 - r.config.features.mahalanobis_level;
    ClaimCheck c;
    c.claim = "Healthy data are multi-modal under trapezoidal operation, so a single-Gaussian Mahalanobis indicator is "
              "unreliable (Fig. 4-5).";
    c.measured = "BIC prefers K = " + std::to_string(best.n_components) +
                 " components for the healthy windows; the " + fixed(100 * r.config.features.mahalanobis_level, 0) +
                 " % chi-square threshold flags " + percent(r.mahalanobis_false_alarm) +
                 " of held-out healthy windows (nominal " + percent(nominal) + ", in-sample " +
                 percent(r.mahalanobis_false_alarm_in_sample) + "); worst-mode AUC against healthy: GMM-NLL " +
                 fixed(r.quality_gmm.min_auc, 3) + ", Mahalanobis " + fixed(r.quality_mahalanobis.min_auc, 3) +
                 "; mode-median monotonicity: GMM-NLL " + fixed(r.quality_gmm.median_monotonicity, 3) +
                 ", Mahalanobis " + fixed(r.quality_mahalanobis.median_monotonicity, 3) + ".";
    const bool multimodal = best.n_components >= 2;
    const bool fa_off = r.mahalanobis_false_alarm >= 2 * nominal;
    const bool worse = r.quality_mahalanobis.min_auc < r.quality_gmm.min_auc ||
                       r.quality_mahalanobis.median_monotonicity < r.quality_gmm.median_monotonicity;
    c.reproduced = multimodal && (fa_off || worse);
    if (!multimodal) c.reason = "BIC finds a single cluster in the healthy windows of this run.";
    else if (!c.reproduced)
      c.reason = "the healthy set is multi-modal, but on these data the Mahalanobis indicator is not measurably worse.";
    else if (!fa_off)
      c.reason = "the false-alarm rate stays near nominal; the unreliability shows in the separation/ordering metrics.";
    out.push_back(c);
  }
  // 3. The most severe mode's predicted life is near 40 % of nominal.
  {
    const auto& m = severe_mode(r);
    ClaimCheck c;
    c.claim = "Under the most severe condition the predicted remaining life drops to about 40 % of nominal (Sec. 6).";
    if (!r.lstm_trained) {
      c.measured = "the LSTM stage was disabled in this configuration.";
      c.reason = "not run";
    } else {
      const double target = health::median(m.sequence_target);
      c.measured = "median predicted Normalized-RUL of " + m.name + " = " + fixed(m.median_prediction, 3) +
                   " (test part " + fixed(m.median_test_prediction, 3) + "); its §5 mode-level value is " +
                   fixed(m.mode_rul_gmm, 3) + " and its median sequence target " + fixed(target, 3) + ".";
      c.reproduced = std::abs(m.median_prediction - 0.4) <= 0.1;
      if (!c.reproduced)
        c.reason = "the LSTM follows its target, the per-window Normalized-RUL of §5; with the reference scenario's "
                   "noise level and the 7-sigma failure reference that target is " +
                   fixed(target, 3) + " for " + m.name +
                   ", so the prediction lands there rather than at the paper's 0.4 (the paper does not publish the "
                   "noise, spring-damper and disturbance-frequency values that fix this level).";
    }
    out.push_back(c);
  }
  return out;
}

std::vector<std::string> write_report(const Results& r, const fs::path& out_dir) {
  fs::create_directories(out_dir);
  Writer w{out_dir, {}, {}, {}};
  const double fs_hz = sample_rate(r);
  const double dt_window = window_hop_seconds(r);

  // ---- artifacts ---------------------------------------------------------------------------
  w.json("config.json", pipeline::config_to_json(r.config));
  {
    io::Table s;
    std::vector<std::string> mode;
    Index n = 0;
    for (const auto& m : r.modes) n += m.alpha.size();
    Vector t(n), a(n);
    Index at = 0;
    for (const auto& m : r.modes) {
      mode.insert(mode.end(), static_cast<std::size_t>(m.alpha.size()), m.name);
      t.segment(at, m.t.size()) = m.t;
      a.segment(at, m.alpha.size()) = m.alpha;
      at += m.alpha.size();
    }
    s.add_column("mode", mode);
    s.add_column("t", t);
    s.add_column("alpha", a);
    w.csv("signals.csv", s);
  }
  {
    io::Table f;
    std::vector<std::string> mode;
    Index n = 0;
    for (const auto& m : r.modes) n += m.features.rows();
    const auto d = static_cast<Index>(r.feature_names.size());
    Matrix values(n, d);
    Vector start(n), hi(n), d2(n), rul(n), rul_m(n);
    Index at = 0;
    for (const auto& m : r.modes) {
      const Index k = m.features.rows();
      mode.insert(mode.end(), static_cast<std::size_t>(k), m.name);
      values.middleRows(at, k) = m.features.values;
      for (Index i = 0; i < k; ++i) start[at + i] = m.t[m.features.starts[static_cast<std::size_t>(i)]];
      hi.segment(at, k) = m.hi_gmm;
      d2.segment(at, k) = m.hi_mahalanobis;
      rul.segment(at, k) = m.rul_gmm;
      rul_m.segment(at, k) = m.rul_mahalanobis;
      at += k;
    }
    f.add_column("mode", mode);
    f.add_column("t_start", start);
    f.add_columns(r.feature_names, values);
    f.add_column("hi_gmm", hi);
    f.add_column("hi_mahalanobis", d2);
    f.add_column("rul_gmm", rul);
    f.add_column("rul_mahalanobis", rul_m);
    w.csv("features.csv", f);
  }
  w.csv("mode_table.csv", mode_table_csv(r));
  {
    io::Table b;
    std::vector<std::string> type;
    const auto n = static_cast<Index>(r.selection.candidates.size());
    Vector k(n), bic(n), aic(n), lb(n);
    for (Index i = 0; i < n; ++i) {
      const auto& c = r.selection.candidates[static_cast<std::size_t>(i)];
      type.emplace_back(gmm::to_string(c.covariance_type));
      k[i] = static_cast<double>(c.n_components);
      bic[i] = c.ok ? c.bic : std::nan("");
      aic[i] = c.ok ? c.aic : std::nan("");
      lb[i] = c.ok ? c.lower_bound : std::nan("");
    }
    b.add_column("covariance_type", type);
    b.add_column("components", k);
    b.add_column("bic", bic);
    b.add_column("aic", aic);
    b.add_column("mean_log_likelihood", lb);
    w.csv("bic.csv", b);
  }
  w.json("gmm_indicator.json", r.gmm_indicator);
  w.json("mahalanobis_indicator.json", r.mahalanobis_indicator);
  if (r.lstm_trained) {
    w.json("lstm_weights.json", r.lstm_weights);
    io::Table p;
    std::vector<std::string> mode, split;
    Index n = 0;
    for (const auto& m : r.modes) n += m.sequence_target.size();
    Vector t0(n), target(n), pred(n);
    Index at = 0;
    static const char* names[] = {"train", "validation", "test"};
    for (const auto& m : r.modes) {
      for (Index i = 0; i < m.sequence_target.size(); ++i, ++at) {
        mode.push_back(m.name);
        split.emplace_back(names[m.sequence_split[static_cast<std::size_t>(i)]]);
        t0[at] = m.t[0] + m.sequence_start[i] * dt_window;
        target[at] = m.sequence_target[i];
        pred[at] = m.sequence_prediction[i];
      }
    }
    p.add_column("mode", mode);
    p.add_column("t_start", t0);
    p.add_column("split", split);
    p.add_column("target", target);
    p.add_column("prediction", pred);
    w.csv("predictions.csv", p);
    io::Table h;
    const auto e = static_cast<Index>(r.history.size());
    Vector ep(e), tr(e), va(e), gn(e);
    for (Index i = 0; i < e; ++i) {
      const auto& rep = r.history[static_cast<std::size_t>(i)];
      ep[i] = static_cast<double>(rep.epoch);
      tr[i] = rep.train_loss;
      va[i] = rep.validation_loss;
      gn[i] = rep.gradient_norm;
    }
    h.add_column("epoch", ep);
    h.add_column("train_loss", tr);
    h.add_column("validation_loss", va);
    h.add_column("gradient_norm", gn);
    w.csv("training_history.csv", h);
  }
  const auto& best = r.selection.candidates[r.selection.best];
  w.json("timings.json", {{"simulate", r.times.simulate},
                          {"features", r.times.features},
                          {"gmm_health", r.times.gmm_health},
                          {"cwt", r.times.cwt},
                          {"lstm", r.times.lstm},
                          {"total", r.times.total},
                          {"gmm_components", best.n_components},
                          {"lstm_epochs", r.history.size()},
                          {"test_rmse", r.test_rmse},
                          {"test_mae", r.test_mae}});

  // ---- report ------------------------------------------------------------------------------
  Markdown md;
  md.line("# phm reproduce — report");
  md.line();
  md.line("Kim, Park, Chun & Lee, *Physics-Aided RUL Prediction of Pick-and-Place Robotic Arm Using Dynamic "
          "Simulation and GMM-Based Health Indicator*, reproduced end to end by `phm` " +
          std::string(version_string()) + ". Configuration: [config.json](config.json).");
  md.line();
  md.line("## Paper claims against this run");
  md.line();
  {
    std::vector<std::vector<std::string>> rows;
    for (const auto& c : check_claims(r))
      rows.push_back({c.claim, c.measured, c.reproduced ? "**reproduced**" : "**not reproduced**", c.reason});
    md.table({"paper", "measured here", "verdict", "reason / caveat"}, rows);
  }

  md.line("## §3 Simulation");
  md.line();
  if (r.config.input) {
    md.line("Input: the user's signal `" + r.config.input->csv + "`, column `" + r.config.input->column +
            "`, segments from column `" + r.config.input->label_column + "` at " + fixed(fs_hz, 1) + " Hz.");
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
    md.table({"mode", "healthy", "samples kept", "integrator steps", "friction events", "drive kinks", "max |alpha| [rad/s^2]"},
             rows);
  }
  md.line(w.figure("fig3_acceleration.png", fig3(r),
                   "Fig. 3 — angular acceleration, healthy (" + r.modes.front().name + ") and most severe (" +
                       severe_mode(r).name + ")",
                   320));
  md.line();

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
  md.line("References (Eq. 6): GMM-NLL HI_H = " + fixed(r.reference_gmm.hi_h, 4) + ", sigma_H = " +
          fixed(r.reference_gmm.sigma_h, 4) + ", HI_F = HI_H + " + fixed(r.reference_gmm.k, 1) + " sigma_H = " +
          fixed(r.reference_gmm.hi_f, 4) + "; Mahalanobis HI_H = " + fixed(r.reference_mahalanobis.hi_h, 4) +
          ", HI_F = " + fixed(r.reference_mahalanobis.hi_f, 4) + ".");
  md.line();
  md.table({"mode", "healthy", "windows", "median HI (Eq. 4)", "Normalized-RUL (Eq. 5)", "median D^2",
            "Normalized-RUL (Mahalanobis)", "D^2 above threshold"},
           mode_rows(r));
  md.line(w.figure("fig6_hi.png", fig6(r), "Fig. 6 — GMM-NLL health indicator per window and mode"));
  md.line();
  md.line(w.figure("fig7_rul.png", fig7(r), "Fig. 7 — Normalized-RUL per mode", 360));
  md.line();
  md.line("Health-indicator quality (window trajectories across the modes in table order; AUC of each degraded mode "
          "against the healthy windows):");
  md.line();
  {
    auto row = [](const std::string& name, const health::QualityMetrics& q) {
      return std::vector<std::string>{name,
                                      fixed(q.monotonicity, 3),
                                      fixed(q.trendability, 3),
                                      fixed(q.prognosability, 3),
                                      fixed(q.median_monotonicity, 3),
                                      fixed(q.mean_auc, 3),
                                      fixed(q.min_auc, 3)};
    };
    md.table({"indicator", "monotonicity", "trendability", "prognosability", "mode-median monotonicity", "mean AUC",
              "min AUC"},
             {row("GMM-NLL", r.quality_gmm), row("Mahalanobis D^2", r.quality_mahalanobis)});
  }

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
      rows.push_back({m.name, fixed(m.mode_rul_gmm, 3), fixed(health::median(m.sequence_target), 3),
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
  w.text("report.md", md.str());
  return w.written;
}

}  // namespace phm::cli
