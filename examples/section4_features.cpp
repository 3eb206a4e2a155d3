// Paper §4: time-domain features of the load acceleration α(t) for modes M0–M9, the PCA
// scatter of healthy and degraded windows (Fig. 4), the healthy set with its 95 % Mahalanobis
// ellipse (Fig. 5), and the numbers behind the paper's argument: mode-wise Mahalanobis medians,
// false-alarm rate on held-out healthy windows, exceedance and AUC per mode, how far the
// healthy D² distribution is from the χ²(8) a single Gaussian would give, and the number of
// healthy clusters BIC prefers (phm::gmm) with their separation.
//
//   build/examples/section4_features [output_dir]                 simulate M0–M9 with phm::dynamics
//   build/examples/section4_features --csv sim.csv [output_dir]   use a simulation CSV instead
//
// The CSV needs an `alpha` column and a `mode` column (M0..M9; `phm simulate` writes both when
// several modes share a file); each run of equal `mode` values is one mode's signal. Its start-up
// transient must already be dropped (phm simulate does), or pass --skip-seconds S (fs from the
// `t` column, else 1 kHz). Without phm::dynamics in the build, --csv is required.
//
// Protocol (our choice; the paper does not state one): windows of 100 samples, hop 100 (docs/reference_scenario.md);
// healthy = M0–M2; within each healthy mode the first 70 % of windows (in time) fit the
// standardizer, the PCA and the Mahalanobis model, the last 30 % are held out for false alarms.
//
// Writes to output_dir (default section4_output): section4_features.csv, section4_pca.csv,
// section4_modes.csv, section4_summary.json, section4_fig4_pca.png and section4_fig5_mahalanobis.png
// (PNG only if gnuplot is installed).
#include "common/gnuplot.hpp"

#include <phm/core/label_runs.hpp>
#include <phm/dynamics.hpp>
#include <phm/features.hpp>
#include <phm/health.hpp>
#include <phm/io.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace ft = phm::features;
using phm::Index;
using phm::Matrix;
using phm::Vector;

struct ModeSignal {
  std::string name;
  Vector alpha;  ///< [rad/s²], transient dropped
};

/// Healthy as the paper's mode table says (Mode::healthy: M0–M2); other labels are degraded.
bool is_healthy(const std::string& name) {
  static const auto modes = phm::dynamics::paper_modes();
  const auto it = std::find_if(modes.begin(), modes.end(), [&](const auto& m) { return m.name == name; });
  return it != modes.end() && it->healthy;
}

std::vector<ModeSignal> load_csv(const std::filesystem::path& path, double skip_seconds) {
  const phm::io::Table table = phm::io::read_csv(path);
  const Vector alpha = table.column("alpha");
  const std::vector<std::string> mode = table.text("mode");
  double fs = 1000.0;
  if (table.has("t")) {
    const Vector t = table.column("t");
    if (t.size() > 1) fs = static_cast<double>(t.size() - 1) / (t[t.size() - 1] - t[0]);
  }
  const auto skip = static_cast<Index>(std::llround(skip_seconds * fs));
  std::vector<ModeSignal> out;
  for (const auto& run : phm::label_runs(mode)) {
    const Index n = run.size() - skip;
    if (n <= 0) throw phm::invalid_argument("section4_features: mode " + run.label + " is shorter than --skip-seconds");
    out.push_back({run.label, alpha.segment(run.begin + skip, n)});
  }
  return out;
}

std::vector<ModeSignal> simulate() {
  namespace dyn = phm::dynamics;
  // the reference scenario (docs/reference_scenario.md): 20 s per mode at 1 kHz, first 1 s dropped, α noise σ = 1 rad/s², seed 42.
  const auto records = dyn::run_scenario(dyn::Drivetrain{}, dyn::paper_modes(), dyn::ScenarioOptions{});
  std::vector<ModeSignal> out;
  for (const auto& r : records) out.push_back({r.name, r.alpha});
  return out;
}

std::vector<double> col(const Matrix& m, Index c) { return {m.col(c).data(), m.col(c).data() + m.rows()}; }

Matrix rows_of(const Matrix& m, const std::vector<Index>& rows) {
  Matrix out(static_cast<Index>(rows.size()), m.cols());
  for (std::size_t r = 0; r < rows.size(); ++r) out.row(static_cast<Index>(r)) = m.row(rows[r]);
  return out;
}

int run(int argc, char** argv) {
  std::filesystem::path csv;
  std::filesystem::path out = "section4_output";
  double skip_seconds = 0.0;
  for (int a = 1; a < argc; ++a) {
    const std::string arg = argv[a];
    if (arg == "--csv" && a + 1 < argc) {
      csv = argv[++a];
    } else if (arg == "--skip-seconds" && a + 1 < argc) {
      skip_seconds = std::stod(argv[++a]);
    } else if (arg == "--help" || arg == "-h") {
      std::printf("usage: section4_features [--csv sim.csv [--skip-seconds S]] [output_dir]\n");
      return 0;
    } else {
      out = arg;
    }
  }
  std::filesystem::create_directories(out);

  std::vector<ModeSignal> modes;
  if (!csv.empty()) {
    modes = load_csv(csv, skip_seconds);
  } else {
    modes = simulate();
  }

  // 1. Features of every window of every mode (paper's eight, reference scenario windows 100/100).
  std::vector<std::string> labels;
  std::vector<double> starts;
  std::vector<Index> fit_rows, held_rows, healthy_rows;
  Matrix x(0, 8);
  std::vector<std::string> names;
  for (const auto& m : modes) {
    const ft::FeatureMatrix fm = ft::extract(m.alpha);
    names = fm.names;
    const Index old = x.rows();
    x.conservativeResize(old + fm.rows(), Eigen::NoChange);
    x.bottomRows(fm.rows()) = fm.values;
    const Index n_fit = (fm.rows() * 7) / 10;
    for (Index k = 0; k < fm.rows(); ++k) {
      labels.push_back(m.name);
      starts.push_back(static_cast<double>(fm.starts[static_cast<std::size_t>(k)]));
      if (!is_healthy(m.name)) continue;
      healthy_rows.push_back(old + k);
      (k < n_fit ? fit_rows : held_rows).push_back(old + k);
    }
  }
  if (fit_rows.size() < 20 || held_rows.empty())
    throw phm::invalid_argument("section4_features: the input needs healthy modes M0, M1, M2 with enough windows");

  // 2. Standardize with the healthy fitting windows (docs/reference_scenario.md), PCA and Mahalanobis on the same set.
  const ft::Standardizer scaler = ft::Standardizer::fit(rows_of(x, fit_rows));
  const Matrix z = scaler.transform(x);
  const Matrix z_fit = rows_of(z, fit_rows);
  const Matrix z_held = rows_of(z, held_rows);
  const ft::Pca pca = ft::Pca::fit(z_fit);
  const Matrix scores = pca.transform(z);
  const ft::MahalanobisModel md = ft::MahalanobisModel::fit(z_fit);
  const double level = 0.95;
  const double thr = md.threshold(level);
  const ft::GaussianFitCheck fit_check = ft::gaussian_fit_check(md, z_fit, level);
  const double far = ft::false_alarm_rate(md, z_held, level);
  const auto sep = ft::mode_separation(md, z, labels, z_held, level);

  // How many clusters BIC finds in the healthy set (reference scenario GMM settings) and how separated they are.
  const phm::health::HealthyClusters clusters = phm::health::healthy_clusters(z_fit);
  const Vector centre_d2 = phm::health::component_centre_d2(md, clusters.mixture);

  // Fig. 5 in the plane of the first two principal components: a 2-D Gaussian on the healthy scores.
  const Matrix s_fit = rows_of(scores, fit_rows).leftCols(2);
  const ft::MahalanobisModel md2 = ft::MahalanobisModel::fit(s_fit);
  const double far2 = ft::false_alarm_rate(md2, rows_of(scores, held_rows).leftCols(2), level);
  const Matrix ellipse = md2.ellipse(level, 181);

  // 3. Report.
  std::printf("Paper §4 on %zu windows of %zu modes (windows 100, hop 100; fit on %zu healthy windows, "
              "%zu held out)\n",
              labels.size(), modes.size(), fit_rows.size(), held_rows.size());
  std::printf("PCA explained variance ratio:");
  for (Index k = 0; k < pca.n_components(); ++k) std::printf(" %.3f", pca.explained_variance_ratio()[k]);
  std::printf("\nMahalanobis (8-D, standardized): threshold chi2_8(0.95) = %.4f, regularization %.1e\n", thr,
              md.regularization());
  std::printf("  finite-sample thresholds for n = %lld: Hotelling new window %.4f, fitted window %.4f\n",
              static_cast<long long>(md.n_samples()), md.threshold(level, ft::ThresholdRule::hotelling_new),
              md.threshold(level, ft::ThresholdRule::hotelling_fitted));
  std::printf("  healthy fit set: mean D2 %.3f (8 for a Gaussian), median %.3f vs chi2 median %.3f, "
              "KS distance to chi2_8 %.3f, exceedance %.3f\n",
              fit_check.mean_d2, fit_check.median_d2, fit_check.chi2_median, fit_check.ks_statistic,
              fit_check.exceedance);
  std::printf("  false-alarm rate on held-out healthy windows: %.3f (nominal %.3f)\n", far, 1.0 - level);
  std::printf("  BIC (full covariance, K = 1..8) prefers K = %lld healthy clusters; least separated pair D2 = %.1f;\n"
              "  D2 of the cluster centres under the single Gaussian:",
              static_cast<long long>(clusters.n_components), clusters.min_separation);
  for (Index k = 0; k < centre_d2.size(); ++k) std::printf(" %.2f", centre_d2[k]);
  std::printf("\n");
  std::printf("  2-D (PC1, PC2) ellipse: false-alarm rate on held-out healthy windows %.3f\n", far2);
  std::printf("\n%-5s %7s %12s %12s %11s %8s %12s\n", "mode", "windows", "median D2", "mean D2", "exceedance",
              "AUC", "centroid D2");
  for (const auto& s : sep)
    std::printf("%-5s %7lld %12.3f %12.3f %11.3f %8.3f %12.3f\n", s.label.c_str(), static_cast<long long>(s.count),
                s.median_d2, s.mean_d2, s.exceedance, s.auc_vs_reference, s.centroid_d2);
  int rises = 0;
  for (std::size_t k = 1; k < sep.size(); ++k) rises += sep[k].median_d2 > sep[k - 1].median_d2 ? 1 : 0;
  std::printf("median D2 increases in %d of %zu consecutive mode steps\n", rises, sep.size() - 1);

  // 4. Files.
  phm::io::Table ft_table;
  ft_table.add_column("mode", labels);
  ft_table.add_column("window_start", Eigen::Map<const Vector>(starts.data(), static_cast<Index>(starts.size())));
  ft_table.add_columns(names, x);
  phm::io::write_csv(out / "section4_features.csv", ft_table);
  phm::io::Table pca_table;
  pca_table.add_column("mode", labels);
  pca_table.add_column("pc1", scores.col(0));
  pca_table.add_column("pc2", scores.col(1));
  pca_table.add_column("d2", md.squared_distance(z));
  phm::io::write_csv(out / "section4_pca.csv", pca_table);
  phm::io::Table mode_table;
  std::vector<std::string> mode_names;
  Vector counts(static_cast<Index>(sep.size())), med(counts.size()), mean(counts.size()), exc(counts.size()),
      auc(counts.size()), cen(counts.size());
  for (std::size_t k = 0; k < sep.size(); ++k) {
    const auto i = static_cast<Index>(k);
    mode_names.push_back(sep[k].label);
    counts[i] = static_cast<double>(sep[k].count);
    med[i] = sep[k].median_d2;
    mean[i] = sep[k].mean_d2;
    exc[i] = sep[k].exceedance;
    auc[i] = sep[k].auc_vs_reference;
    cen[i] = sep[k].centroid_d2;
  }
  mode_table.add_column("mode", mode_names);
  mode_table.add_columns({"windows", "median_d2", "mean_d2", "exceedance", "auc_vs_heldout_healthy", "centroid_d2"},
                         (Matrix(counts.size(), 6) << counts, med, mean, exc, auc, cen).finished());
  phm::io::write_csv(out / "section4_modes.csv", mode_table);
  phm::io::write_json(out / "section4_summary.json",
                      {{"format", "phm.section4"},
                       {"version", 1},
                       {"level", level},
                       {"threshold", thr},
                       {"false_alarm_rate_heldout", far},
                       {"false_alarm_rate_heldout_pc12", far2},
                       {"ks_statistic", fit_check.ks_statistic},
                       {"bic_clusters", clusters.n_components},
                       {"bic_k", clusters.k},
                       {"bic", clusters.bic},
                       {"cluster_min_separation_d2", clusters.min_separation},
                       {"mean_d2_fit", fit_check.mean_d2},
                       {"standardizer", scaler.to_json()},
                       {"pca", pca.to_json()},
                       {"mahalanobis", md.to_json()}});

  // 5. Figures (skipped with a note when gnuplot is missing).
  std::vector<phm::plot::Series> fig4;
  std::vector<phm::plot::Series> fig5;
  const char* colours[] = {"black", "gray30", "gray60", "dark-green", "web-green", "orange", "dark-orange",
                           "red", "dark-red", "magenta"};
  for (std::size_t m = 0; m < modes.size(); ++m) {
    phm::plot::Series s{modes[m].name, {}, {}, ""};
    for (Index r = 0; r < scores.rows(); ++r)
      if (labels[static_cast<std::size_t>(r)] == modes[m].name) {
        s.x.push_back(scores(r, 0));
        s.y.push_back(scores(r, 1));
      }
    s.style = std::string("points pt 7 ps 0.35 lc rgb '") + colours[m % 10] + "'";
    if (is_healthy(modes[m].name)) {
      phm::plot::Series h = s;
      h.style = "points pt 7 ps 0.35 lc rgb 'black'";
      fig5.push_back(h);
    }
    fig4.push_back(std::move(s));
  }
  if (fig5.size() > 1) {  // one black series for the healthy set, as in the paper
    for (std::size_t k = 1; k < fig5.size(); ++k) {
      fig5[0].x.insert(fig5[0].x.end(), fig5[k].x.begin(), fig5[k].x.end());
      fig5[0].y.insert(fig5[0].y.end(), fig5[k].y.begin(), fig5[k].y.end());
    }
    fig5.resize(1);
    fig5[0].title = "healthy (M0-M2)";
  }
  fig5.push_back({"95 % Mahalanobis ellipse", col(ellipse, 0), col(ellipse, 1), "lines lw 2 lc rgb 'red'"});
  std::string error;
  const bool ok4 = phm::plot::render_png(
      {phm::plot::Figure{"Fig. 4: PCA of the standardized time-domain features (fit on healthy windows)", "PC1", "PC2",
                         fig4, false, ""}},
      out / "section4_fig4_pca.png", 1000, 700, &error);
  const bool ok5 = ok4 && phm::plot::render_png(
      {phm::plot::Figure{"Fig. 5: healthy windows and the 95 % Mahalanobis ellipse (PC1-PC2 plane)", "PC1", "PC2",
                         fig5, false, ""}},
      out / "section4_fig5_mahalanobis.png", 1000, 700, &error);
  if (!ok4 || !ok5) std::printf("figures skipped: %s\n", error.c_str());
  std::printf("wrote %s\n", out.string().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "section4_features: error: %s\n", e.what());
    return 1;
  }
}
