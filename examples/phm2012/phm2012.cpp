// The IEEE PHM 2012 prognostic challenge, honestly (docs/phm2012.md):
//   1. read the 6 Learning_set bearings (run to failure) and the 11 Test_set bearings (cut short)
//      with phm::fleet (columns 5, 6 = horizontal, vertical acceleration; snapshot k at 10·k s);
//   2. choose every setting on the learning bearings only, by leave-one-bearing-out: each learning
//      bearing is predicted, at cut points of its life, by an estimator fitted on the other five;
//   3. fit the chosen setting on the 6 learning bearings and predict at the end of the 11 test
//      bearings; the actual RULs of the challenge document (§5.2) are used once, for the score.
//
//   build/dev/examples/phm2012_challenge /path/to/femto [--out out/phm2012] [--quick]
//
// Writes <out>/phm2012_report.md (tables), <out>/*.csv and figures <out>/*.png (gnuplot).
#include <phm/fleet.hpp>
#include <phm/io.hpp>
#include <phm/prognostics.hpp>

#include "common/gnuplot.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
namespace prog = phm::prognostics;
using phm::Index;
using phm::Vector;

/// Actual RULs of the 11 test bearings [s], challenge document §5.2. Used once, for the score.
const std::map<std::string, double> actual_rul = {
    {"Bearing1_3", 5730}, {"Bearing1_4", 339},  {"Bearing1_5", 1610}, {"Bearing1_6", 1460},
    {"Bearing1_7", 7570}, {"Bearing2_3", 7530}, {"Bearing2_4", 1390}, {"Bearing2_5", 3090},
    {"Bearing2_6", 1290}, {"Bearing2_7", 580},  {"Bearing3_3", 820}};

/// Life fractions at which a held-out learning bearing is cut (the estimator's own default).
const std::vector<double> loo_cuts = {0.3, 0.5, 0.7, 0.9};

struct Candidate {
  std::string name;
  prog::RulEstimatorOptions options;
};

/// One prediction of a held-out (or test) bearing at one cut.
struct Row {
  std::string unit;
  double age = 0, truth = 0, rul = 0, lower = 0, upper = 0;
  std::string status;
};

struct Evaluation {
  std::vector<Row> rows;
  double score = 0, coverage = 0;
};

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

std::vector<fs::path> bearings(const fs::path& set) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(set))
    if (e.is_directory()) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

prog::Fleet read_set(const fs::path& set) {
  phm::fleet::SnapshotOptions o;
  o.pattern = "acc_*.csv";
  o.columns = {"5", "6"};
  o.sampling_rate = 25600.0;
  o.interval = 10.0;
  o.progress = [](std::string_view stage, std::size_t done, std::size_t total) {
    if (done == total || done % 2048 == 0) std::fprintf(stderr, "\r[%s] %zu/%zu", std::string(stage).c_str(), done, total);
    if (done == total) std::fprintf(stderr, "\n");
  };
  return phm::fleet::read_snapshot_folders(bearings(set), o);
}

std::string fmt(double v, int digits = 0) {
  if (std::isinf(v)) return "∞";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// The settings compared by leave-one-bearing-out; nothing here is chosen with the test answers.
std::vector<Candidate> candidates(bool quick) {
  std::vector<Candidate> out;
  prog::RulEstimatorOptions base;
  base.samples = quick ? 400 : 1000;
  base.threads = 0;
  out.push_back({"fused indicator, learned threshold, model by LOO", base});
  if (quick) return out;
  auto maha = base;
  maha.indicator = prog::IndicatorKind::mahalanobis;
  out.push_back({"Mahalanobis indicator, learned threshold, model by LOO", maha});
  auto limit = base;
  limit.threshold.learned = false;
  limit.threshold.feature = "c5_peak";
  limit.threshold.value = 20.0;  // the challenge stopped a test when the vibration exceeded 20 g
  out.push_back({"horizontal peak abs(acc) with the physical 20 g limit, model by LOO", limit});
  auto ewma = base;
  ewma.smoothing.kind = prog::SmoothingKind::ewma;
  out.push_back({"fused indicator, EWMA smoothing, model by LOO", ewma});
  // each model forced, on the fused EWMA indicator and on the horizontal peak (raw feature)
  for (const auto kind : {prog::ModelKind::exponential, prog::ModelKind::linear, prog::ModelKind::particle_filter,
                          prog::ModelKind::similarity, prog::ModelKind::weibull}) {
    auto forced = ewma;
    forced.model = kind;
    out.push_back({"fused indicator, EWMA, " + std::string(prog::to_string(kind)), forced});
    auto peak = forced;
    peak.indicator = prog::IndicatorKind::feature;
    peak.indicator_feature = "c5_peak";
    if (kind != prog::ModelKind::weibull) out.push_back({"horizontal peak abs(acc), EWMA, " + std::string(prog::to_string(kind)), peak});
  }
  // the similarity model around its defaults: threshold quantile, baseline length, EWMA weight
  auto sim = ewma;
  sim.model = prog::ModelKind::similarity;
  for (const double q : {0.25, 0.1}) {
    auto c = sim;
    c.threshold.quantile = q;
    out.push_back({"fused, EWMA, similarity, threshold quantile " + fmt(q, 2), c});
  }
  for (const double f : {0.05, 0.2}) {
    auto c = sim;
    c.baseline.fraction = f;
    out.push_back({"fused, EWMA, similarity, baseline fraction " + fmt(f, 2), c});
  }
  for (const double a : {0.1, 0.4}) {
    auto c = sim;
    c.smoothing.ewma_alpha = a;
    out.push_back({"fused, EWMA alpha " + fmt(a, 1) + ", similarity", c});
  }
  // The point quantile (docs/prognostics.md §Point estimate) and the onset switch (§Onset), on the
  // similarity model and on the trend models that the switch may rescue; chosen like everything else.
  for (const double z : {0.0, 3.0, 6.0, 10.0, 20.0, 40.0, 80.0})
    for (const double q : {0.5, 0.4, 0.3, 0.2, 0.1}) {
      if (z == 0 && q == 0.5) continue;  // the plain similarity row above
      auto c = sim;
      c.onset_z = z;
      c.point_quantile = q;
      out.push_back({"fused, EWMA, similarity, onset z " + (z > 0 ? fmt(z, 0) : std::string("off")) +
                         ", point quantile " + fmt(q, 1),
                     c});
    }
  for (const auto kind : {prog::ModelKind::particle_filter, prog::ModelKind::exponential})
    for (const double z : {6.0, 20.0, 40.0})
      for (const double q : {0.5, 0.3}) {
        auto c = ewma;
        c.model = kind;
        c.onset_z = z;
        c.point_quantile = q;
        out.push_back({"fused, EWMA, " + std::string(prog::to_string(kind)) + ", onset z " + fmt(z, 0) +
                           ", point quantile " + fmt(q, 1),
                       c});
      }
  return out;
}

Row predict_row(const prog::RulEstimator& est, const prog::UnitHistory& unit, Index rows, double level) {
  const auto cut = unit.prefix(rows);
  const auto p = est.predict(cut, level);
  return {unit.name, cut.last_time(), unit.last_time() - cut.last_time(), p.rul, p.lower, p.upper,
          std::string(prog::to_string(p.status))};
}

void summarise(Evaluation& e) {
  Vector pred(static_cast<Index>(e.rows.size())), truth(pred.size()), lo(pred.size()), hi(pred.size());
  for (std::size_t i = 0; i < e.rows.size(); ++i) {
    const auto k = static_cast<Index>(i);
    pred(k) = e.rows[i].rul, truth(k) = e.rows[i].truth, lo(k) = e.rows[i].lower, hi(k) = e.rows[i].upper;
  }
  e.score = prog::phm2012_score(pred, truth);
  e.coverage = prog::interval_coverage(lo, hi, truth);
}

/// Leave-one-bearing-out: every learning bearing predicted at `cuts` by a fit on the other five.
Evaluation leave_one_out(const prog::Fleet& learning, const prog::RulEstimatorOptions& options,
                         const std::vector<double>& cuts) {
  Evaluation e;
  for (std::size_t i = 0; i < learning.units.size(); ++i) {
    const auto est = prog::RulEstimator::fit(learning.without_unit(i), options);
    const auto& unit = learning.units[i];
    for (const double f : cuts) {
      const auto rows = std::max<Index>(2, static_cast<Index>(std::lround(f * static_cast<double>(unit.rows()))));
      e.rows.push_back(predict_row(est, unit, std::min(rows, unit.rows() - 1), options.level));
    }
  }
  summarise(e);
  return e;
}

/// The constant RUL that maximises the mean accuracy over `rows` (grid of 10 s steps).
double best_constant(const std::vector<Row>& rows) {
  double best = 0, best_score = -1;
  for (double c = 10; c <= 30000; c += 10) {
    double s = 0;
    for (const auto& r : rows) s += prog::phm2012_accuracy(c, r.truth);
    if (s > best_score) best_score = s, best = c;
  }
  return best;
}

double constant_score(const std::vector<Row>& rows, double c) {
  double s = 0;
  for (const auto& r : rows) s += prog::phm2012_accuracy(c, r.truth);
  return s / static_cast<double>(rows.size());
}


void write_rows(const fs::path& path, const std::vector<Row>& rows) {
  std::ostringstream os;
  os << "unit,time,true_rul,rul,rul_lower,rul_upper,status\n";
  for (const auto& r : rows)
    os << r.unit << ',' << phm::io::format_number(r.age) << ',' << phm::io::format_number(r.truth) << ','
       << phm::io::format_number(r.rul) << ',' << phm::io::format_number(r.lower) << ','
       << phm::io::format_number(r.upper) << ',' << r.status << '\n';
  phm::io::write_file_atomic(path, os.str());
}

/// Indicator of every learning bearing with the failure threshold (fitted on all six).
void plot_indicators(const prog::RulEstimator& est, const prog::Fleet& learning, const fs::path& out) {
  std::vector<phm::plot::Panel> panels;
  phm::plot::Figure f{"Health indicator of the learning bearings (causal smoothing) and the failure threshold",
                      "age [s]", "indicator", {}, false, "set termoption noenhanced"};
  double tmax = 0;
  for (const auto& u : learning.units) {
    const Vector hi = est.indicator(u);
    phm::plot::Series s{u.name, {}, {}, "lines"};
    for (Index i = 0; i < u.rows(); ++i) s.x.push_back(u.time(i)), s.y.push_back(hi(i));
    tmax = std::max(tmax, u.last_time());
    f.series.push_back(std::move(s));
  }
  f.series.push_back({"threshold", {0.0, tmax}, {est.threshold(), est.threshold()}, "lines dt 2 lw 2 lc rgb 'black'"});
  panels.emplace_back(std::move(f));
  std::string why;
  if (!phm::plot::render_png(panels, out, 1000, 520, &why)) std::fprintf(stderr, "figure %s: %s\n", out.c_str(), why.c_str());
}

/// RUL over time of each held-out learning bearing: median, interval, truth and the α-λ cone (α = 0.2).
void plot_rul_over_time(const std::vector<Row>& rows, const prog::Fleet& learning, const fs::path& out) {
  std::vector<phm::plot::Panel> panels;
  for (const auto& u : learning.units) {
    phm::plot::Figure f{u.name + " held out: RUL predicted by the other five (90 % interval) vs truth", "age [s]",
                        "RUL [s]", {}, false, "set key inside right top\nset termoption noenhanced"};
    phm::plot::Series med{"predicted RUL", {}, {}, "linespoints pt 7 ps 0.6 lc rgb 'blue'"};
    phm::plot::Series lo{"interval", {}, {}, "lines lc rgb '#8888ff'"}, hi{"", {}, {}, "lines lc rgb '#8888ff'"};
    for (const auto& r : rows) {
      if (r.unit != u.name) continue;
      med.x.push_back(r.age), med.y.push_back(r.rul);
      lo.x.push_back(r.age), lo.y.push_back(r.lower);
      hi.x.push_back(r.age), hi.y.push_back(std::isinf(r.upper) ? 3.0 * u.last_time() : r.upper);
    }
    const double T = u.last_time();
    f.series = {med, lo, hi, {"true RUL", {0, T}, {T, 0}, "lines lw 2 lc rgb 'black'"},
                {"α-λ cone ±20 %", {0, T}, {1.2 * T, 0}, "lines dt 2 lc rgb 'red'"},
                {"", {0, T}, {0.8 * T, 0}, "lines dt 2 lc rgb 'red'"}};
    f.extra += "\nset yrange [0:" + fmt(2.0 * T) + "]";
    panels.emplace_back(std::move(f));
  }
  std::string why;
  if (!phm::plot::render_png(panels, out, 1000, 300, &why)) std::fprintf(stderr, "figure %s: %s\n", out.c_str(), why.c_str());
}

}  // namespace

int main(int argc, char** argv) try {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s /path/to/femto [--out DIR] [--quick]\n", argv[0]);
    return 2;
  }
  const fs::path root = argv[1];
  fs::path out = "out/phm2012";
  bool quick = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc) out = argv[++i];
    else if (a == "--quick") quick = true;
    else throw phm::invalid_argument("phm2012: unknown argument '" + a + "'");
  }
  fs::create_directories(out);
  const auto t0 = std::chrono::steady_clock::now();
  const prog::Fleet learning = read_set(root / "Learning_set");
  const prog::Fleet test = read_set(root / "Test_set");
  std::fprintf(stderr, "read + features: %.1f s\n", seconds_since(t0));

  // 1. choose the setting by leave-one-bearing-out on the learning bearings only
  std::ostringstream md;
  md << "# IEEE PHM 2012 challenge with phm (generated by examples/phm2012)\n\n";
  md << "## Leave-one-bearing-out on the 6 learning bearings (cuts at 30/50/70/90 % of life)\n\n";
  md << "| setting | LOO score | LOO 90 % coverage | criterion | seconds |\n|---|---|---|---|---|\n";
  auto cands = candidates(quick);
  std::size_t chosen = 0;
  double best_criterion = -1e300;
  std::vector<Evaluation> evals;
  const std::size_t grid_size = cands.size();
  for (std::size_t c = 0; c < cands.size() || (c == grid_size && !quick); ++c) {
    // Second stage (third version of this page): the best grid setting with its intervals calibrated by
    // split conformal on the inner leave-one-unit-out rows of the five fitted bearings, and the stacked
    // ensemble of all five models with the same onset and point quantile; chosen by the same criterion.
    if (c == grid_size) {
      for (const auto kind : {prog::CalibrationKind::log, prog::CalibrationKind::additive}) {
        auto calibrated = cands[chosen];
        calibrated.options.calibration = kind;
        calibrated.name += ", " + std::string(prog::to_string(kind)) + "-calibrated intervals";
        cands.push_back(calibrated);
      }
      auto ensemble = cands[chosen];
      ensemble.options.model = prog::ModelKind::ensemble;
      ensemble.name += " -> stacked ensemble of the five models";
      cands.push_back(ensemble);
      ensemble.options.calibration = prog::CalibrationKind::log;
      ensemble.name += ", log-calibrated intervals";
      cands.push_back(ensemble);
    }
    const auto t = std::chrono::steady_clock::now();
    evals.push_back(leave_one_out(learning, cands[c].options, loo_cuts));
    const auto& e = evals.back();
    const double criterion = e.score - std::max(0.0, cands[c].options.level - e.coverage);
    md << "| " << cands[c].name << " | " << fmt(e.score, 3) << " | " << fmt(e.coverage, 2) << " | " << fmt(criterion, 3)
       << " | " << fmt(seconds_since(t), 1) << " |\n";
    std::fprintf(stderr, "LOO %-70s score %.3f coverage %.2f (%.1f s)\n", cands[c].name.c_str(), e.score, e.coverage,
                 seconds_since(t));
    if (criterion > best_criterion) best_criterion = criterion, chosen = c;
  }
  const auto& options = cands[chosen].options;
  const double honest_constant = best_constant(evals[chosen].rows);
  md << "\nChosen (largest score − max(0, 0.9 − coverage)): **" << cands[chosen].name << "**.\n";
  write_rows(out / "loo_predictions.csv", evals[chosen].rows);

  // 2. fit on all six, predict the end of the eleven test bearings
  const auto final_est = prog::RulEstimator::fit(learning, options);
  std::vector<Row> rows;
  for (const auto& u : test.units) {
    auto p = final_est.predict(u, options.level);
    rows.push_back({u.name, u.last_time(), actual_rul.at(u.name), p.rul, p.lower, p.upper,
                    std::string(prog::to_string(p.status))});
  }
  // 3. the answers, used once
  Evaluation result{rows, 0, 0};
  summarise(result);
  write_rows(out / "test_predictions.csv", rows);
  md << "\nModel in use after fitting on all six: `" << prog::to_string(final_est.model()) << "`, threshold "
     << fmt(final_est.threshold(), 3) << ".\n\n## The 11 test bearings (actual RULs used once, here)\n\n";
  md << "| bearing | age at cut [s] | predicted RUL [s] | 90 % interval [s] | actual RUL [s] | %Er | A | in interval | status |\n";
  md << "|---|---|---|---|---|---|---|---|---|\n";
  int inside = 0;
  for (const auto& r : rows) {
    const bool in = r.lower <= r.truth && r.truth <= r.upper;
    inside += in;
    md << "| " << r.unit << " | " << fmt(r.age) << " | " << fmt(r.rul) << " | [" << fmt(r.lower) << ", " << fmt(r.upper)
       << "] | " << fmt(r.truth) << " | " << fmt(prog::phm2012_percent_error(r.rul, r.truth), 1) << " | "
       << fmt(prog::phm2012_accuracy(r.rul, r.truth), 3) << " | " << (in ? "yes" : "no") << " | " << r.status << " |\n";
  }
  const double oracle = best_constant(rows);
  md << "\n**Score " << fmt(result.score, 4) << "**, 90 % intervals holding the actual RUL: **" << inside
     << " of 11**.\n\n| baseline | constant RUL [s] | test score |\n|---|---|---|\n";
  md << "| constant chosen on the learning LOO cuts (honest) | " << fmt(honest_constant) << " | "
     << fmt(constant_score(rows, honest_constant), 4) << " |\n";
  md << "| best constant chosen WITH the test answers (not a method; reference only) | " << fmt(oracle) << " | "
     << fmt(constant_score(rows, oracle), 4) << " |\n";
  std::printf("PHM 2012 score %.4f, coverage %d/11 (%s)\n", result.score, inside, cands[chosen].name.c_str());

  // 4. figures of the learning bearings
  plot_indicators(final_est, learning, out / "indicators.png");
  std::vector<double> dense;
  for (int k = 1; k <= (quick ? 5 : 15); ++k) dense.push_back(static_cast<double>(k) / (quick ? 6.0 : 16.0));
  const auto dense_eval = leave_one_out(learning, options, dense);
  write_rows(out / "loo_rul_over_time.csv", dense_eval.rows);
  plot_rul_over_time(dense_eval.rows, learning, out / "rul_over_time.png");
  md << "\nFigures: `indicators.png`, `rul_over_time.png`. Total time " << fmt(seconds_since(t0), 1) << " s.\n";
  phm::io::write_file_atomic(out / "phm2012_report.md", md.str());
  std::fprintf(stderr, "wrote %s (%.1f s)\n", (out / "phm2012_report.md").c_str(), seconds_since(t0));
  return 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "phm2012: error: %s\n", e.what());
  return 1;
}
