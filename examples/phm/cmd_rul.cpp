// `phm rul`: remaining useful life in the input's time unit, with an interval, from run-to-failure
// fleets (docs/fleet.md, docs/prognostics.md).
//
//   phm rul fit --units DIR... --pattern 'acc_*.csv' --columns 5,6 --fs 25600 --interval 10 --out model.json
//   phm rul predict --model model.json --units DIR... --pattern 'acc_*.csv' --columns 5,6 --fs 25600 --interval 10 --out rul.csv
//   phm rul fit --in train.csv --unit-column unit --time-column cycle [--columns a,b,...] --out model.json
//   phm rul predict --model model.json --in test.csv --unit-column unit --time-column cycle --out rul.csv
//
// The model file {"format": "phm.rul.cli", "version": 1, "input": {...}, "estimator": {phm.rul}}
// holds how the input was read (snapshot settings or table columns) and the fitted estimator
// (features, baselines, indicator, threshold, model).
#include "command.hpp"

#include <phm/fleet.hpp>
#include <phm/io.hpp>
#include <phm/prognostics.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace {

using nlohmann::json;
namespace prog = phm::prognostics;

/// How the fleet is read: folders of snapshots or one long table.
struct InputArgs {
  std::vector<std::string> units;
  std::string in;
  std::string pattern = "acc_*.csv";
  std::vector<std::string> columns;
  double fs = 25600.0;
  double interval = 10.0;
  std::string unit_column = "unit";
  std::string time_column = "time";
  unsigned threads = 0;
  bool quiet = false;
};

struct FitArgs {
  InputArgs input;
  std::string out;
  std::string model = "automatic";
  std::string indicator = "fused";
  std::string indicator_feature;
  std::string limit;  // FEATURE=VALUE
  double threshold = std::nan("");
  double threshold_quantile = 0.5;
  long baseline_rows = 0;
  double baseline_fraction = 0.1;
  std::string smoothing = "moving_median";
  long smooth_window = 9;
  double ewma_alpha = 0.2;
  double level = 0.9;
  double point_quantile = 0.5;
  double onset_z = 0;
  long samples = 2000;
  std::uint64_t seed = phm::default_seed;
  std::string loo_out;
  long loo_folds = 0;
  long loo_random_cuts = 0;
  std::string selection_metric = "phm2012";
  std::string calibration = "none";
};

struct PredictArgs {
  InputArgs input;
  std::string model, out;
  double level = 0.9;
  bool all_times = false;
};

void add_input_options(CLI::App* cmd, InputArgs& a) {
  auto* units = cmd->add_option("--units", a.units, "unit folders of snapshot files (one unit per folder)");
  auto* in = cmd->add_option("--in", a.in, "long table CSV: one row per unit and time");
  units->excludes(in);
  cmd->add_option("--pattern", a.pattern, "snapshot file glob (natural order: acc_2 < acc_10)")->capture_default_str();
  cmd->add_option("--columns", a.columns,
                  "snapshots: channels by 1-based index or header name; table: feature columns (default: every "
                  "numeric column but unit and time)")
      ->delimiter(',');
  cmd->add_option("--fs", a.fs, "snapshot sampling rate [Hz]")->capture_default_str();
  cmd->add_option("--interval", a.interval, "time between snapshots (the time unit of the RUL)")->capture_default_str();
  cmd->add_option("--unit-column", a.unit_column, "table: unit id column")->capture_default_str();
  cmd->add_option("--time-column", a.time_column, "table: time column (the time unit of the RUL)")->capture_default_str();
  cmd->add_option("--threads", a.threads, "reader threads (0: all cores); results do not depend on it")
      ->capture_default_str();
  cmd->add_flag("--quiet", a.quiet, "no progress on stderr");
}

json input_json(const InputArgs& a) {
  if (!a.units.empty())
    return {{"kind", "snapshots"}, {"pattern", a.pattern}, {"columns", a.columns}, {"fs", a.fs},
            {"interval", a.interval}};
  return {{"kind", "table"}, {"unit_column", a.unit_column}, {"time_column", a.time_column}, {"columns", a.columns}};
}

prog::Fleet read_fleet(const InputArgs& a, const char* where) {
  using namespace phm;
  if (a.units.empty() == a.in.empty()) throw invalid_argument(std::string(where) + ": give --units DIR... or --in FILE");
  const cli::Progress progress(a.quiet);
  const cli::Stopwatch clock;
  prog::Fleet fleet;
  if (!a.units.empty()) {
    fleet::SnapshotOptions o;
    o.pattern = a.pattern;
    o.columns = a.columns.empty() ? std::vector<std::string>{"5", "6"} : a.columns;
    o.sampling_rate = a.fs;
    o.interval = a.interval;
    o.threads = a.threads;
    o.progress = [&progress](std::string_view s, std::size_t d, std::size_t t) { progress(s, d, t); };
    fleet = fleet::read_snapshot_folders({a.units.begin(), a.units.end()}, o);
  } else {
    fleet = fleet::read_unit_table(a.in, {.unit_column = a.unit_column, .time_column = a.time_column, .columns = a.columns});
  }
  progress.stage_done("read", clock.seconds());
  return fleet;
}

/// Settings the model was fitted with that predict must repeat (the snapshot features depend on them).
void check_same_input(const json& fitted, const InputArgs& a) {
  using phm::invalid_argument;
  const std::string kind = fitted.at("kind").get<std::string>();
  const std::string given = a.units.empty() ? "table" : "snapshots";
  if (kind != given)
    throw invalid_argument("phm rul predict: the model was fitted on " + kind + " input, but " + given + " were given");
  if (kind != "snapshots") return;
  for (const char* key : {"fs", "interval"}) {
    const double want = fitted.at(key).get<double>();
    const double got = std::string(key) == "fs" ? a.fs : a.interval;
    if (want != got)
      throw invalid_argument("phm rul predict: --" + std::string(key) + " " + phm::io::format_number(got) +
                             " differs from the model's " + phm::io::format_number(want));
  }
}

prog::ThresholdOptions threshold_options(const FitArgs& a) {
  prog::ThresholdOptions t;
  t.quantile = a.threshold_quantile;
  if (!a.limit.empty()) {
    const auto eq = a.limit.find('=');
    if (eq == std::string::npos || eq == 0)
      throw phm::invalid_argument("phm rul fit: --limit must look like FEATURE=VALUE (e.g. c5_peak=20), got '" +
                                  a.limit + "'");
    t.learned = false;
    t.feature = a.limit.substr(0, eq);
    try {
      t.value = std::stod(a.limit.substr(eq + 1));
    } catch (const std::exception&) {
      throw phm::invalid_argument("phm rul fit: --limit value is not a number: '" + a.limit + "'");
    }
  } else if (!std::isnan(a.threshold)) {
    t.learned = false;
    t.value = a.threshold;
  }
  return t;
}

prog::RulEstimatorOptions estimator_options(const FitArgs& a) {
  prog::RulEstimatorOptions o;
  o.baseline.rows = a.baseline_rows;
  o.baseline.fraction = a.baseline_fraction;
  o.indicator = prog::indicator_kind_from_string(a.indicator);
  o.indicator_feature = a.indicator_feature;
  o.smoothing.kind = prog::smoothing_kind_from_string(a.smoothing);
  o.smoothing.window = a.smooth_window;
  o.smoothing.ewma_alpha = a.ewma_alpha;
  o.model = prog::model_kind_from_string(a.model);
  o.threshold = threshold_options(a);
  o.level = a.level;
  o.point_quantile = a.point_quantile;
  o.onset_z = a.onset_z;
  o.samples = a.samples;
  o.seed = a.seed;
  o.threads = a.input.threads;
  o.loo_folds = a.loo_folds;
  o.loo_random_cuts = a.loo_random_cuts;
  o.selection_metric = prog::selection_metric_from_string(a.selection_metric);
  o.calibration = prog::calibration_kind_from_string(a.calibration);
  return o;
}

void write_loo(const std::string& path, const prog::LooReport& report) {
  phm::io::Table t;
  std::vector<std::string> model, unit;
  std::vector<double> cut, truth, pred, lo, hi;
  for (const auto& m : report.models)
    for (std::size_t i = 0; i < m.units.size(); ++i) {
      model.push_back(m.model);
      unit.push_back(m.units[i]);
      cut.push_back(m.cut_time[i]), truth.push_back(m.true_rul[i]), pred.push_back(m.predicted_rul[i]);
      lo.push_back(m.lower[i]), hi.push_back(m.upper[i]);
    }
  auto vec = [](const std::vector<double>& v) { return Eigen::Map<const phm::Vector>(v.data(), static_cast<phm::Index>(v.size())); };
  t.add_column("model", std::move(model));
  t.add_column("unit", std::move(unit));
  t.add_column("time", vec(cut));
  t.add_column("true_rul", vec(truth));
  t.add_column("rul", vec(pred));
  t.add_column("rul_lower", vec(lo));
  t.add_column("rul_upper", vec(hi));
  phm::io::write_csv(path, t);
}

void run_fit(const FitArgs& a) {
  using namespace phm;
  const auto options = estimator_options(a);  // parse every option before reading any data
  // --loo writes the predictions of the leave-one-unit-out evaluation; a fixed model without
  // calibration runs none, so the option would be ignored: a usage error (docs/fleet.md).
  const bool evaluated = options.model == prog::ModelKind::automatic || options.model == prog::ModelKind::ensemble ||
                         options.calibration != prog::CalibrationKind::none;
  if (!a.loo_out.empty() && !evaluated)
    throw CLI::ValidationError("--loo", "needs the leave-one-unit-out evaluation, which --model " + a.model +
                                            " with --calibration none does not run (use --model automatic or "
                                            "ensemble, or a --calibration)");
  const prog::Fleet fleet = read_fleet(a.input, "phm rul fit");
  const cli::Progress progress(a.input.quiet);
  const cli::Stopwatch clock;
  const auto estimator = prog::RulEstimator::fit(
      fleet, options, [&progress](std::string_view s, std::size_t d, std::size_t t) { progress(s, d, t); });
  json input = input_json(a.input);
  if (input["kind"] == "table") input["columns"] = fleet.feature_names;
  // The estimator document keeps the whole leave-one-unit-out report (its rows also go to --loo);
  // "loo_summary" repeats the per-model scores so a reader need not walk the per-row arrays.
  const json est = estimator.to_json();
  json summary = json::array();
  for (const auto& m : estimator.selection_report().models)
    summary.push_back({{"model", m.model}, {"score", m.score}, {"coverage", m.coverage}, {"criterion", m.criterion}});
  if (estimator.selection_report().calibrated_coverage > 0)
    summary.push_back({{"model", "calibrated " + estimator.selection_report().chosen},
                       {"coverage", estimator.selection_report().calibrated_coverage}});
  const json doc = {{"format", "phm.rul.cli"}, {"version", 1}, {"input", input}, {"estimator", est},
                    {"loo_summary", summary}};
  if (!a.loo_out.empty() && !estimator.selection_report().models.empty()) write_loo(a.loo_out, estimator.selection_report());
  io::write_json(a.out, doc);
  if (!a.input.quiet) {
    std::fprintf(stderr, "[rul fit] %zu units, %zu features, model %s, threshold %.6g\n", fleet.units.size(),
                 estimator.feature_names().size(), std::string(prog::to_string(estimator.model())).c_str(),
                 estimator.threshold());
    const auto& report = estimator.selection_report();
    for (std::size_t i = 0; i < report.models.size(); ++i) {
      const auto& m = report.models[i];
      std::fprintf(stderr, "[rul fit] leave-one-unit-out %-16s score %.3f coverage %.2f", m.model.c_str(), m.score,
                   m.coverage);
      if (i < report.weights.size()) std::fprintf(stderr, " weight %.3f", report.weights[i]);
      std::fprintf(stderr, "\n");
    }
    if (report.calibrated_coverage > 0)
      std::fprintf(stderr, "[rul fit] calibrated intervals: offset %.4g, leave-one-unit-out coverage %.2f\n",
                   report.calibration_offset, report.calibrated_coverage);
  }
  progress.stage_done("rul fit", clock.seconds());
}

/// The model's features from `fleet`, refusing data that lacks one (named).
prog::Fleet model_features(const prog::Fleet& fleet, const std::vector<std::string>& wanted, const std::string& source) {
  for (const auto& w : wanted)
    if (std::find(fleet.feature_names.begin(), fleet.feature_names.end(), w) == fleet.feature_names.end())
      throw phm::invalid_argument("phm rul predict: " + source + " has no feature '" + w + "' that the model needs");
  return fleet.select_features(wanted);
}

void run_predict(PredictArgs a) {
  using namespace phm;
  const json doc = io::read_json(a.model);
  io::check_format(doc, "phm.rul.cli", 1, "phm rul predict: " + a.model);
  // Every type error of the model names the file and the key (io::in_json_file).
  const json& input = *io::in_json_file(a.model, [&]() -> const json* { return &doc.at("input"); });
  io::in_json_file(a.model, [&] { return (check_same_input(input, a.input), 0); });
  if (!a.input.units.empty() && a.input.columns.empty())
    a.input.columns = io::in_json_file(a.model, [&] { return input.at("columns").get<std::vector<std::string>>(); });
  const auto estimator = io::in_json_file(a.model, [&] { return prog::RulEstimator::from_json(doc.at("estimator")); });
  const std::string source = a.input.units.empty() ? a.input.in : "the unit folders";
  prog::Fleet fleet = model_features(read_fleet(a.input, "phm rul predict"), estimator.feature_names(), source);
  for (auto& unit : fleet.units) unit.complete = false;  // histories cut short: the RUL is unknown
  std::vector<prog::RulPrediction> rows;
  const cli::Progress progress(a.input.quiet);
  for (std::size_t u = 0; u < fleet.units.size(); ++u) {
    const auto& unit = fleet.units[u];
    if (a.all_times) {
      auto all = estimator.predict_all_times(unit, a.level);
      rows.insert(rows.end(), all.begin(), all.end());
    } else {
      rows.push_back(estimator.predict(unit, a.level));
    }
    progress("predict", u + 1, fleet.units.size());
  }
  io::Table t;
  std::vector<std::string> unit, status, model;
  Vector time(static_cast<Index>(rows.size())), rul(time.size()), lo(time.size()), hi(time.size()), mean(time.size()),
      indicator(time.size()), threshold(time.size()), level(time.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    const auto k = static_cast<Index>(i);
    unit.push_back(r.unit), status.emplace_back(prog::to_string(r.status)), model.push_back(r.model);
    time(k) = r.time, rul(k) = r.rul, lo(k) = r.lower, hi(k) = r.upper, mean(k) = r.mean;
    indicator(k) = r.indicator, threshold(k) = r.threshold, level(k) = r.level;
  }
  t.add_column("unit", std::move(unit));
  t.add_column("time", time);
  t.add_column("rul", rul);
  t.add_column("rul_lower", lo);
  t.add_column("rul_upper", hi);
  t.add_column("status", std::move(status));
  t.add_column("level", level);
  t.add_column("rul_mean", mean);
  t.add_column("indicator", indicator);
  t.add_column("threshold", threshold);
  t.add_column("model", std::move(model));
  io::write_csv(a.out, t);
}

void setup_fit(CLI::App* cmd) {
  auto f = std::make_shared<FitArgs>();
  auto* fit = cmd->add_subcommand("fit", "Fit a RUL estimator on run-to-failure units (each unit's last time is its "
                                         "failure time) and write it as JSON.");
  add_input_options(fit, f->input);
  fit->add_option("--out", f->out, "model JSON (written atomically)")->required();
  fit->add_option("--model", f->model, "automatic (leave-one-unit-out choice), ensemble (stacked mixture of all "
                                       "five), exponential, linear, particle_filter, similarity or weibull")
      ->capture_default_str();
  fit->add_option("--loo-folds", f->loo_folds, "model evaluation: 0 = leave one unit out, K >= 2 = K folds")
      ->capture_default_str();
  fit->add_option("--loo-random-cuts", f->loo_random_cuts, "model evaluation: cut each held-out unit at N random "
                                                           "life fractions in [0.3, 0.9] (0: at 0.3, 0.5, 0.7, 0.9)")
      ->capture_default_str();
  fit->add_option("--selection-metric", f->selection_metric, "model evaluation score: phm2012 or rmse")
      ->capture_default_str();
  fit->add_option("--calibration", f->calibration, "interval calibration from the evaluation's residuals (split "
                                                   "conformal): none, additive or log")->capture_default_str();
  fit->add_option("--indicator", f->indicator, "fused, mahalanobis, gmm_nll or feature")->capture_default_str();
  fit->add_option("--indicator-feature", f->indicator_feature, "the feature of --indicator feature");
  fit->add_option("--limit", f->limit, "physical failure limit on a raw feature, FEATURE=VALUE (e.g. c5_peak=20 "
                                       "for 20 g); default: learned from the training units' end of life");
  fit->add_option("--threshold", f->threshold, "failure threshold on the indicator scale (default: learned)");
  fit->add_option("--threshold-quantile", f->threshold_quantile, "learned threshold: quantile of the end-of-life "
                                                                 "indicator values")->capture_default_str();
  fit->add_option("--baseline-rows", f->baseline_rows, "healthy baseline: first N rows of each unit (0: a fraction)")
      ->capture_default_str();
  fit->add_option("--baseline-fraction", f->baseline_fraction, "healthy baseline: fraction of the median training "
                                                               "life")->capture_default_str();
  fit->add_option("--smoothing", f->smoothing, "none, moving_median or ewma (causal)")->capture_default_str();
  fit->add_option("--smooth-window", f->smooth_window, "moving-median window [rows]")->capture_default_str();
  fit->add_option("--ewma-alpha", f->ewma_alpha, "EWMA weight of the newest row")->capture_default_str();
  fit->add_option("--level", f->level, "default interval probability")->capture_default_str();
  fit->add_option("--point-quantile", f->point_quantile, "the reported RUL is this quantile of the RUL distribution "
                                                         "(0.5 = median; lower when late predictions cost more)")
      ->capture_default_str();
  fit->add_option("--onset-z", f->onset_z, "lifetime model until the smoothed indicator's robust z on its own "
                                           "baseline exceeds this, then --model (0 = off)")
      ->capture_default_str();
  fit->add_option("--samples", f->samples, "Monte-Carlo samples / particles")->capture_default_str();
  fit->add_option("--seed", f->seed, "random seed")->capture_default_str();
  fit->add_option("--loo", f->loo_out, "write the leave-one-unit-out predictions of the model selection (CSV)");
  fit->callback([f] { run_fit(*f); });
}

void setup_predict(CLI::App* cmd) {
  auto p = std::make_shared<PredictArgs>();
  auto* predict = cmd->add_subcommand("predict", "RUL of every unit at its last time (or every time), with an "
                                                 "interval: unit,time,rul,rul_lower,rul_upper,status,...");
  add_input_options(predict, p->input);
  predict->add_option("--model", p->model, "model JSON from `phm rul fit`")->required();
  predict->add_option("--out", p->out, "output CSV (written atomically)")->required();
  predict->add_option("--level", p->level, "interval probability")->capture_default_str();
  predict->add_flag("--all-times", p->all_times, "one row per time of every unit (each from the rows up to it)");
  predict->callback([p] { run_predict(*p); });
}

void setup_rul(CLI::App& app) {
  auto* cmd = app.add_subcommand("rul", "Remaining useful life with an interval from run-to-failure fleets: fit, "
                                        "predict.");
  cmd->require_subcommand(1);
  setup_fit(cmd);
  setup_predict(cmd);
}

}  // namespace

PHM_CLI_COMMAND(rul, 70, setup_rul)
