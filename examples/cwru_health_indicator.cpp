// The GMM-NLL health indicator on real bearing data (CWRU, drive end, 48 kHz, 1 HP): fit on the
// healthy class, score every class, compare with the Mahalanobis baseline.
//
//   build/examples/cwru_health_indicator [features.csv] [output_dir]
//   (default: examples/data/cwru/cwru_48k_drive_end_1hp_features.csv next to the sources,
//    output to cwru_output)
//
// The first 70 % of the Normal_1 windows (in file order) train the standardizer, the mixture
// (K by BIC over 1..8, full covariances, 5 restarts, reg 1e-6, seed 42) and the one-Gaussian
// baseline; the other 30 % are held out, so the healthy row of the table is not in-sample.
// Prints per class: windows, median HI, Normalized-RUL of the median (Eq. 5 with HI_F = HI_H +
// 7σ_H from the training windows), the fraction beyond HI_F and the AUC against held-out healthy.
#include "common/gnuplot.hpp"

#include <phm/health.hpp>
#include <phm/io.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>


int main(int argc, char** argv) try {
  using namespace phm;
  const std::filesystem::path default_csv =
      std::filesystem::path(__FILE__).parent_path() / "data/cwru/cwru_48k_drive_end_1hp_features.csv";
  const std::filesystem::path csv = argc > 1 ? std::filesystem::path(argv[1]) : default_csv;
  const std::filesystem::path out = argc > 2 ? argv[2] : "cwru_output";
  std::filesystem::create_directories(out);

  const io::Table table = io::read_csv(csv);
  const std::vector<std::string> names = table.numeric_names({"fault"});
  const Matrix X = table.matrix(names);
  const std::vector<std::string> fault = table.text("fault");
  std::vector<std::string> classes = fault;
  std::sort(classes.begin(), classes.end());
  classes.erase(std::unique(classes.begin(), classes.end()), classes.end());
  std::vector<int> label(fault.size());
  for (std::size_t i = 0; i < fault.size(); ++i)
    label[i] = static_cast<int>(std::find(classes.begin(), classes.end(), fault[i]) - classes.begin());
  const int normal = static_cast<int>(std::find(classes.begin(), classes.end(), "Normal_1") - classes.begin());
  if (normal == static_cast<int>(classes.size())) throw invalid_argument("no Normal_1 rows in " + csv.string());

  // Train / held-out split of the healthy class, in file order.
  std::vector<Index> healthy_rows;
  for (std::size_t i = 0; i < label.size(); ++i)
    if (label[i] == normal) healthy_rows.push_back(static_cast<Index>(i));
  const auto n_train = static_cast<std::size_t>(0.7 * static_cast<double>(healthy_rows.size()));
  const std::vector<Index> train(healthy_rows.begin(), healthy_rows.begin() + static_cast<std::ptrdiff_t>(n_train));
  const Matrix Xtrain = X(train, Eigen::all);
  std::vector<int> group = label;  // the held-out healthy windows keep label `normal`
  const int train_label = -1;
  for (Index r : train) group[static_cast<std::size_t>(r)] = train_label;

  const health::GmmNllIndicator gmm = health::GmmNllIndicator::fit(Xtrain);
  const health::MahalanobisIndicator maha = health::MahalanobisIndicator::fit(Xtrain);
  std::printf("CWRU 48 kHz drive end, 1 HP: %ld windows x %ld features, %zu classes; trained on %zu Normal_1 windows\n",
              static_cast<long>(X.rows()), static_cast<long>(X.cols()), classes.size(), n_train);
  std::printf("BIC over K = 1..8 (full):");
  for (const auto& c : gmm.selection()->candidates) std::printf(" %ld:%.1f", static_cast<long>(c.n_components), c.bic);
  std::printf("  -> K = %ld\n\n", static_cast<long>(gmm.model().n_components()));

  const health::HealthIndicator* indicators[] = {&gmm, &maha};
  std::map<std::string, std::vector<health::ModeSummary>> tables;
  std::map<std::string, Vector> his;
  for (const auto* ind : indicators) {
    const Vector hi = ind->evaluate(X);
    const health::HealthReference ref =
        health::HealthReference::from_healthy(health::select_modes(hi, group, {train_label}));
    tables[std::string(ind->name())] = health::mode_table(hi, group, ref, {normal});
    his[std::string(ind->name())] = hi;
    std::printf("%-12s HI_H = %.4g, sigma_H = %.4g, HI_F = %.4g\n", std::string(ind->name()).c_str(), ref.hi_h,
                ref.sigma_h, ref.hi_f);
  }
  std::printf("\n%-14s %5s | %10s %6s %7s %6s | %10s %6s %7s %6s\n", "class", "n", "GMM med HI", "N-RUL", "beyondF",
              "AUC", "D2 median", "N-RUL", "beyondF", "AUC");
  io::Table csv_out;
  std::vector<std::string> cls_col;
  std::vector<double> cols[8];
  const auto& tg = tables["gmm_nll"];
  const auto& tm = tables["mahalanobis"];
  for (std::size_t i = 0; i < tg.size(); ++i) {
    const std::string name = tg[i].mode == train_label ? "Normal_1/train" : classes[static_cast<std::size_t>(tg[i].mode)];
    const std::string shown = tg[i].mode == normal ? "Normal_1/held" : name;
    std::printf("%-14s %5ld | %10.4g %6.3f %7.3f %6.3f | %10.4g %6.3f %7.3f %6.3f\n", shown.c_str(),
                static_cast<long>(tg[i].count), tg[i].median, tg[i].normalized_rul, tg[i].beyond_failure, tg[i].auc,
                tm[i].median, tm[i].normalized_rul, tm[i].beyond_failure, tm[i].auc);
    cls_col.push_back(shown);
    const double v[8] = {tg[i].median, tg[i].normalized_rul, tg[i].beyond_failure, tg[i].auc,
                         tm[i].median, tm[i].normalized_rul, tm[i].beyond_failure, tm[i].auc};
    for (int c = 0; c < 8; ++c) cols[c].push_back(v[c]);
  }
  csv_out.add_column("class", cls_col);
  const char* col_names[8] = {"gmm_median_hi", "gmm_normalized_rul", "gmm_beyond_hi_f", "gmm_auc",
                              "mahalanobis_median_d2", "mahalanobis_normalized_rul", "mahalanobis_beyond_hi_f",
                              "mahalanobis_auc"};
  for (int c = 0; c < 8; ++c)
    csv_out.add_column(col_names[c], Eigen::Map<const Vector>(cols[c].data(), static_cast<Index>(cols[c].size())));
  io::write_csv(out / "cwru_classes.csv", csv_out);
  io::write_json(out / "cwru_gmm_nll.json", gmm.to_json());

  // Figure: HI of every window by class (log scale: faults lie orders of magnitude above).
  plot::Figure f;
  f.title = "CWRU: GMM-NLL health indicator by class (fit on 70 % of Normal_1)";
  f.xlabel = "class";
  f.ylabel = "HI = -log p(x) (shifted to min 1)";
  f.log_y = true;
  const Vector& hi = his["gmm_nll"];
  const double shift = 1.0 - hi.minCoeff();
  std::string xt = "set xtics rotate by 30 right (";
  for (std::size_t c = 0; c < classes.size(); ++c) {
    plot::Series s{classes[c], {}, {}, "points pt 7 ps 0.3"};
    for (std::size_t i = 0; i < label.size(); ++i)
      if (label[i] == static_cast<int>(c)) {
        s.x.push_back(static_cast<double>(c) + 0.3 * (static_cast<double>(i % 7) / 6.0 - 0.5));
        s.y.push_back(hi[static_cast<Index>(i)] + shift);
      }
    f.series.push_back(std::move(s));
    xt += (c ? ", \"" : "\"") + classes[c] + "\" " + std::to_string(c);
  }
  f.extra = xt + ")\nset key off";
  std::string error;
  if (plot::render_png({f}, out / "cwru_hi.png", 1000, 480, &error))
    std::printf("\nfigure: %s\n", (out / "cwru_hi.png").string().c_str());
  else
    std::printf("\nfigure skipped: %s\n", error.c_str());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "cwru_health_indicator: error: %s\n", e.what());
  return 1;
}
