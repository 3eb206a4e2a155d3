// Paper §5: the GMM-NLL health indicator (Eq. 3), mode medians (Eq. 4), Normalized-RUL
// (Eqs. 5–6) on the reference scenario, next to the Mahalanobis baseline (Figs. 6 and 7).
//
//   build/examples/section5_health_indicator [output_dir]
//       simulates M0–M9 (phm::dynamics, the reference scenario (docs/reference_scenario.md)) and extracts the paper's
//       eight features from α (phm::features, windows of 100 samples, hop 100)
//   build/examples/section5_health_indicator --features features.csv [--label-column mode] [output_dir]
//       uses a features CSV instead (e.g. from `phm features --label-column mode`): labels
//       "M0".."M9" (or integers 0..9), every run of equal labels one mode, feature columns =
//       every numeric column except window_start / t / time; the modes the paper's table marks
//       healthy (Mode::healthy: M0–M2) are the training modes.
//
// Writes <dir>/section5_windows.csv (per window: mode, HI, Normalized-RUL of both indicators),
// <dir>/section5_modes.csv, <dir>/section5_gmm_nll.json, <dir>/section5_fig6.png and
// <dir>/section5_fig7.png (if gnuplot is installed), and prints the BIC curve, the per-mode
// table and the HI quality metrics of GMM-NLL and Mahalanobis side by side.
#include "common/gnuplot.hpp"

#include <phm/core/label_runs.hpp>
#include <phm/dynamics.hpp>
#include <phm/features.hpp>
#include <phm/health.hpp>
#include <phm/io.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

namespace {

struct Data {
  phm::Matrix X;
  std::vector<int> modes;
  std::vector<std::string> mode_names;  // index -> name
  std::vector<int> healthy;
};

/// Healthy as the paper's mode table says (Mode::healthy: M0–M2); an integer label k means Mk.
bool is_healthy(const std::string& label) {
  static const auto modes = phm::dynamics::paper_modes();
  const bool integer = !label.empty() && label.find_first_not_of("0123456789") == std::string::npos;
  const std::string name = integer ? "M" + label : label;
  const auto it = std::find_if(modes.begin(), modes.end(), [&](const auto& m) { return m.name == name; });
  return it != modes.end() && it->healthy;
}

/// Every run of equal labels is one mode, in file order (phm::label_runs).
Data from_csv(const std::string& path, const std::string& label_column) {
  const phm::io::Table t = phm::io::read_csv(path);
  Data d;
  const auto names = t.numeric_names({label_column, "window_start", "t", "time"});
  d.X = t.matrix(names);
  const auto runs = phm::label_runs(t.text(label_column));
  for (std::size_t k = 0; k < runs.size(); ++k) {
    d.modes.insert(d.modes.end(), static_cast<std::size_t>(runs[k].size()), static_cast<int>(k));
    d.mode_names.push_back(runs[k].name());
    if (is_healthy(runs[k].label)) d.healthy.push_back(static_cast<int>(k));
  }
  if (d.healthy.empty())
    throw phm::invalid_argument("section5_health_indicator: no label of column '" + label_column +
                                "' names a healthy mode of the paper's table (M0-M2)");
  return d;
}

Data simulate() {
  namespace dyn = phm::dynamics;
  const auto table = dyn::paper_modes();
  const auto records = dyn::run_scenario(dyn::Drivetrain{}, table, dyn::ScenarioOptions{});
  Data d;
  std::vector<phm::Matrix> blocks;
  phm::Index rows = 0;
  for (std::size_t m = 0; m < records.size(); ++m) {
    const auto f = phm::features::extract(records[m].alpha);
    blocks.push_back(f.values);
    rows += f.rows();
    d.modes.insert(d.modes.end(), static_cast<std::size_t>(f.rows()), static_cast<int>(m));
    d.mode_names.push_back(records[m].name);
    if (records[m].healthy) d.healthy.push_back(static_cast<int>(m));
  }
  d.X.resize(rows, blocks.front().cols());
  phm::Index r = 0;
  for (const auto& b : blocks) {
    d.X.middleRows(r, b.rows()) = b;
    r += b.rows();
  }
  return d;
}


}  // namespace

int main(int argc, char** argv) try {
  using namespace phm;
  std::string features_csv, label_column = "mode", out_dir = "section5_output";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--features" && i + 1 < argc)
      features_csv = argv[++i];
    else if (a == "--label-column" && i + 1 < argc)
      label_column = argv[++i];
    else
      out_dir = a;
  }
  const std::filesystem::path out = out_dir;
  std::filesystem::create_directories(out);

  const auto t0 = std::chrono::steady_clock::now();
  const Data data = features_csv.empty() ? simulate() : from_csv(features_csv, label_column);
  const auto t1 = std::chrono::steady_clock::now();
  std::vector<Index> healthy_rows;
  for (std::size_t i = 0; i < data.modes.size(); ++i)
    if (std::find(data.healthy.begin(), data.healthy.end(), data.modes[i]) != data.healthy.end())
      healthy_rows.push_back(static_cast<Index>(i));
  const Matrix Xh = data.X(healthy_rows, Eigen::all);

  // reference scenario defaults: standardise on healthy windows; full GMM, K by BIC over 1..8, 5 restarts,
  // reg_covar 1e-6, seed 42; Mahalanobis: one Gaussian on the same standardised windows.
  const health::GmmNllIndicator gmm = health::GmmNllIndicator::fit(Xh);
  const health::MahalanobisIndicator maha = health::MahalanobisIndicator::fit(Xh);
  const auto t2 = std::chrono::steady_clock::now();
  std::printf("%s: %ld windows x %ld features, %zu modes; healthy (training) windows: %zu\n",
              features_csv.empty() ? "simulated reference scenario" : features_csv.c_str(),
              static_cast<long>(data.X.rows()), static_cast<long>(data.X.cols()), data.mode_names.size(),
              healthy_rows.size());
  std::printf("BIC (full covariance) over K:");
  for (const auto& c : gmm.selection()->candidates)
    std::printf(" %ld:%.1f%s", static_cast<long>(c.n_components), c.bic, c.ok ? "" : "(failed)");
  std::printf("  -> K = %ld (%s after %ld EM iterations)\n", static_cast<long>(gmm.model().n_components()),
              std::string(gmm::to_string(gmm.fit_result()->status)).c_str(),
              static_cast<long>(gmm.fit_result()->n_iter));

  struct Result {
    std::string name;
    Vector hi;
    health::HealthReference ref;
    std::vector<health::ModeSummary> table;
    health::QualityMetrics q;
  };
  std::vector<int> order;
  for (std::size_t m = 0; m < data.mode_names.size(); ++m) order.push_back(static_cast<int>(m));
  std::vector<Result> results;
  for (const health::HealthIndicator* ind : {static_cast<const health::HealthIndicator*>(&gmm),
                                             static_cast<const health::HealthIndicator*>(&maha)}) {
    Result r;
    r.name = std::string(ind->name());
    r.hi = ind->evaluate(data.X);
    r.ref = health::HealthReference::from_healthy(health::select_modes(r.hi, data.modes, data.healthy));  // Eq. (6)
    r.table = health::mode_table(r.hi, data.modes, r.ref, data.healthy);
    r.q = health::quality_metrics(r.hi, data.modes, order, data.healthy);
    results.push_back(std::move(r));
  }
  const Result& G = results[0];
  const Result& M = results[1];
  std::printf("\nGMM-NLL:     HI_H = %.4f, sigma_H = %.4f, HI_F = HI_H + 7 sigma_H = %.4f\n", G.ref.hi_h, G.ref.sigma_h,
              G.ref.hi_f);
  std::printf("Mahalanobis: HI_H = %.4f, sigma_H = %.4f, HI_F = %.4f (chi2(%ld) 95 %% threshold %.4f)\n", M.ref.hi_h,
              M.ref.sigma_h, M.ref.hi_f, static_cast<long>(data.X.cols()), maha.chi2_threshold(0.95));

  std::printf("\n%-5s %5s | %12s %9s %9s %6s | %12s %9s %6s\n", "mode", "n", "HI_k (GMM)", "N-RUL_k", "win N-RUL",
              "AUC", "D2_k (Mah.)", "N-RUL_k", "AUC");
  for (std::size_t i = 0; i < G.table.size(); ++i) {
    const auto& g = G.table[i];
    const auto& m = M.table[i];
    std::printf("%-5s %5ld | %12.4f %9.3f %9.3f %6.3f | %12.4f %9.3f %6.3f\n",
                data.mode_names[static_cast<std::size_t>(g.mode)].c_str(), static_cast<long>(g.count), g.median,
                g.normalized_rul, g.median_window_rul, g.auc, m.median, m.normalized_rul, m.auc);
  }
  std::printf("\nHI quality (window trajectories along M0..M%zu)   GMM-NLL   Mahalanobis\n", data.mode_names.size() - 1);
  const auto row = [](const char* name, double a, double b) { std::printf("  %-44s %8.3f %12.3f\n", name, a, b); };
  row("monotonicity (Coble & Hines, sign)", G.q.monotonicity, M.q.monotonicity);
  row("trendability (min |Pearson|)", G.q.trendability, M.q.trendability);
  row("prognosability", G.q.prognosability, M.q.prognosability);
  row("monotonicity of the mode medians", G.q.median_monotonicity, M.q.median_monotonicity);
  row("separability: mean AUC vs healthy (M3..)", G.q.mean_auc, M.q.mean_auc);
  row("separability: min AUC vs healthy", G.q.min_auc, M.q.min_auc);

  // Files.
  io::Table w;
  std::vector<std::string> labels;
  for (int m : data.modes) labels.push_back(data.mode_names[static_cast<std::size_t>(m)]);
  w.add_column("mode", labels);
  w.add_column("gmm_nll", G.hi);
  w.add_column("gmm_normalized_rul", G.ref.normalized_rul(G.hi));
  w.add_column("mahalanobis_d2", M.hi);
  w.add_column("mahalanobis_normalized_rul", M.ref.normalized_rul(M.hi));
  io::write_csv(out / "section5_windows.csv", w);
  io::Table mt;
  std::vector<std::string> mnames;
  std::vector<double> cols[6];
  for (std::size_t i = 0; i < G.table.size(); ++i) {
    mnames.push_back(data.mode_names[static_cast<std::size_t>(G.table[i].mode)]);
    const double v[6] = {G.table[i].median, G.table[i].normalized_rul, G.table[i].auc,
                         M.table[i].median, M.table[i].normalized_rul, M.table[i].auc};
    for (int c = 0; c < 6; ++c) cols[c].push_back(v[c]);
  }
  mt.add_column("mode", mnames);
  const char* cn[6] = {"gmm_median_hi", "gmm_normalized_rul", "gmm_auc", "mahalanobis_median_d2",
                       "mahalanobis_normalized_rul", "mahalanobis_auc"};
  for (int c = 0; c < 6; ++c) mt.add_column(cn[c], Eigen::Map<const Vector>(cols[c].data(), static_cast<Index>(cols[c].size())));
  io::write_csv(out / "section5_modes.csv", mt);
  io::write_json(out / "section5_gmm_nll.json", gmm.to_json());

  // Fig. 6: mode-wise distribution of the GMM-NLL (every window, jittered, plus medians and references).
  std::string xt = "set xtics (";
  for (std::size_t m = 0; m < data.mode_names.size(); ++m)
    xt += (m ? ", \"" : "\"") + data.mode_names[m] + "\" " + std::to_string(m);
  xt += ")\nset key inside top left";
  std::vector<plot::Panel> fig6;
  for (const Result* r : {&G, &M}) {
    plot::Figure f;
    f.title = r == &G ? "Fig. 6: GMM-NLL health indicator by mode (y clipped at the 98th percentile)"
                       : "Mahalanobis D^2 by mode (baseline)";
    f.xlabel = "degradation mode";
    f.ylabel = r == &G ? "HI = -log p(x)" : "D^2";
    plot::Series pts{"windows", {}, {}, "points pt 7 ps 0.3 lc rgb '#7090c0'"};
    for (std::size_t i = 0; i < data.modes.size(); ++i) {
      pts.x.push_back(data.modes[i] + 0.35 * (static_cast<double>(i % 11) / 10.0 - 0.5));
      pts.y.push_back(r->hi[static_cast<Index>(i)]);
    }
    plot::Series med{"mode median (Eq. 4)", {}, {}, "linespoints pt 5 lw 2 lc rgb '#000000'"};
    for (const auto& s : r->table) {
      med.x.push_back(s.mode);
      med.y.push_back(s.median);
    }
    const double x1 = static_cast<double>(data.mode_names.size()) - 0.5;
    f.series = {pts, med, {"HI_H", {-0.5, x1}, {r->ref.hi_h, r->ref.hi_h}, "lines dt 2 lc rgb '#008000'"},
                {"HI_F = HI_H + 7 sigma_H", {-0.5, x1}, {r->ref.hi_f, r->ref.hi_f}, "lines dt 2 lc rgb '#c00000'"}};
    // Clip the y axis at the 98th percentile so that the healthy modes stay readable.
    f.extra = xt + "\nset yrange [" + std::to_string(r->hi.minCoeff() - 1.0) + ":" +
              std::to_string(health::quantile(r->hi, 0.98)) + "]";
    fig6.emplace_back(f);
  }
  // Fig. 7: Normalized-RUL per mode.
  plot::Figure f7;
  f7.title = "Fig. 7: Normalized-RUL per mode (Eq. 5)";
  f7.xlabel = "degradation mode";
  f7.ylabel = "Normalized-RUL";
  f7.extra = xt + "\nset yrange [0:1.1]\nset boxwidth 0.35\nset style fill solid 0.6";
  plot::Series bg{"GMM-NLL", {}, {}, "boxes lc rgb '#3060c0'"}, bm{"Mahalanobis", {}, {}, "boxes lc rgb '#c08030'"};
  for (std::size_t i = 0; i < G.table.size(); ++i) {
    bg.x.push_back(G.table[i].mode - 0.18);
    bg.y.push_back(G.table[i].normalized_rul);
    bm.x.push_back(M.table[i].mode + 0.18);
    bm.y.push_back(M.table[i].normalized_rul);
  }
  f7.series = {bg, bm};
  std::string error;
  for (const auto& [name, panels] : {std::pair{std::string("section5_fig6.png"), fig6},
                                     std::pair{std::string("section5_fig7.png"), std::vector<plot::Panel>{f7}}}) {
    if (plot::render_png(panels, out / name, 1000, 400, &error))
      std::printf("figure: %s\n", (out / name).string().c_str());
    else
      std::printf("figure skipped: %s\n", error.c_str());
  }
  std::printf("data %.2f s, fits %.2f s\n", std::chrono::duration<double>(t1 - t0).count(),
              std::chrono::duration<double>(t2 - t1).count());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "section5_health_indicator: error: %s\n", e.what());
  return 1;
}
