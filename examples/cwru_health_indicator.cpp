// The GMM-NLL health indicator on real bearing data (CWRU, drive end, 48 kHz, 1 HP): fit on the
// healthy class, score every class, compare with the Mahalanobis baseline.
//
//   cwru_health_indicator features.csv [output_dir]
//   (the data ship in examples/data/cwru/cwru_48k_drive_end_1hp_features.csv, installed under
//    share/phm/examples/data/cwru/; output to cwru_output by default)
//
// It uses only the installed library (no plotting helper): the per-window HI is written to
// <output_dir>/cwru_windows.csv for any plotting tool.
//
// The first 70 % of the Normal_1 windows (in file order) train the standardizer, the mixture
// (K by BIC over 1..8, full covariances, 5 restarts, reg 1e-6, seed 42) and the one-Gaussian
// baseline; the other 30 % are held out, so the healthy row of the table is not in-sample.
// Prints per class: windows, median HI, Normalized-RUL of the median (Eq. 5 with HI_F = HI_H +
// 7σ_H from the training windows), the fraction beyond HI_F and the AUC against held-out healthy.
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
  if (argc < 2 || argc > 3) {
    std::fprintf(stderr, "usage: cwru_health_indicator features.csv [output_dir]\n");
    return 2;
  }
  const std::filesystem::path csv = argv[1];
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

  // Per window: class and both indicators, for plotting (faults lie orders of magnitude above).
  io::Table windows;
  windows.add_column("class", fault);
  windows.add_column("hi_gmm_nll", his["gmm_nll"]);
  windows.add_column("hi_mahalanobis", his["mahalanobis"]);
  io::write_csv(out / "cwru_windows.csv", windows);
  std::printf("\nper-window HI: %s\n", (out / "cwru_windows.csv").string().c_str());
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "cwru_health_indicator: error: %s\n", e.what());
  return 1;
}
