// phm::pipeline::run — the stages of the paper, in order (docs/reproduce.md).
#include <phm/io.hpp>
#include <phm/pipeline/run.hpp>
#include <phm/prognostics.hpp>

#include "detail/stack_modes.hpp"

#include <algorithm>
#include <chrono>
#include <map>
#include <set>

namespace phm::pipeline {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void report(const ProgressCallback& progress, std::string_view stage, std::size_t done, std::size_t total) {
  if (progress) progress(stage, done, total);
}

/// §3: the simulated modes, transient dropped, noise added (phm::dynamics).
void simulate(const Config& config, std::vector<ModeResult>& modes, const ProgressCallback& progress) {
  auto scenario = config.simulation.scenario;
  scenario.threads = config.threads;
  auto records = dynamics::run_scenario(config.simulation.drivetrain, config.simulation.modes, scenario, progress);
  for (auto& rec : records) {
    ModeResult m;
    m.name = rec.name;
    m.healthy = rec.healthy;
    m.t = std::move(rec.t);
    m.alpha = std::move(rec.alpha);
    m.integration = rec.stats;
    modes.push_back(std::move(m));
  }
}

/// The user's recorded signal, cut into segments at every change of label.
void load_input(const SignalInput& in, std::vector<ModeResult>& modes) {
  const auto table = io::read_csv(in.csv);
  const Vector signal = table.column(in.column);
  const auto labels = table.text(in.label_column);
  PHM_CHECK(signal.size() > 0, "input.csv", "'", in.csv, "' has no rows");
  check_all_finite(signal, "input.csv", ("column '" + in.column + "'").c_str());
  const std::set<std::string> healthy(in.healthy_labels.begin(), in.healthy_labels.end());
  for (const auto& h : healthy)
    PHM_CHECK(std::find(labels.begin(), labels.end(), h) != labels.end(), "input.healthy_labels",
              "label '", h, "' does not occur in column '", in.label_column, "' of '", in.csv, "'");
  const auto skip = static_cast<Index>(std::llround(in.skip_seconds * in.sample_rate));
  for (const auto& run : label_runs(labels)) {
    const Index first = run.begin + skip;
    if (first >= run.end) continue;
    ModeResult m;
    m.name = run.name();
    m.healthy = healthy.count(run.label) > 0;
    m.alpha = signal.segment(first, run.end - first);
    m.t = Vector::LinSpaced(run.end - first, static_cast<double>(first), static_cast<double>(run.end - 1)) / in.sample_rate;
    modes.push_back(std::move(m));
  }
}

/// Rows of `parts` one after another (d columns).
Matrix vstack(const std::vector<Matrix>& parts, Index d) {
  Index rows = 0;
  for (const auto& p : parts) rows += p.rows();
  Matrix out(rows, d);
  Index r = 0;
  for (const auto& p : parts) {
    out.middleRows(r, p.rows()) = p;
    r += p.rows();
  }
  return out;
}

/// Rows of the (healthy) modes' matrices or vectors, in mode order.
template <class Get>
auto stack(const std::vector<ModeResult>& modes, bool healthy_only, Get get) {
  return detail::stack_modes(modes, healthy_only, get);
}

/// §4: features, standardization, PCA, the Mahalanobis baseline and its false-alarm rates.
void features_stage(const Config& config, double fs, Results& res) {
  const auto set = config.features.extended ? features::FeatureSet::extended(fs)
                                            : features::FeatureSet::paper();
  for (auto& m : res.modes) m.features = features::extract(m.alpha, config.features.windows, set);
  res.feature_names = res.modes.front().features.names;
  const auto d = static_cast<Index>(res.feature_names.size());
  const Matrix healthy = stack(res.modes, true, [](const ModeResult& m) -> const Matrix& { return m.features.values; });
  PHM_CHECK(healthy.rows() > 2 * d, "phm::pipeline::run", "the healthy modes give ", healthy.rows(),
            " windows, too few for ", d, " features (need more than ", 2 * d, ")");
  res.scaler = features::Standardizer::fit(healthy);
  const Matrix z_healthy = res.scaler.transform(healthy);
  res.pca = features::Pca::fit(z_healthy);
  const Index pcs = std::min<Index>(2, res.pca.n_components());
  res.mahalanobis = features::MahalanobisModel::fit(z_healthy);
  res.mahalanobis_threshold = res.mahalanobis.threshold(config.features.mahalanobis_level);
  res.mahalanobis_false_alarm_in_sample =
      features::false_alarm_rate(res.mahalanobis, z_healthy, config.features.mahalanobis_level);

  // Held-out false alarms: the last `holdout_fraction` of every healthy mode is scored by a
  // Gaussian fitted on the rest (chronological, like the LSTM split). D² is affine invariant, so
  // the scaler fitted on all healthy windows leaks nothing into the held-out part.
  std::vector<Matrix> z_modes;  // standardised features of every mode, computed once
  for (const auto& m : res.modes) z_modes.push_back(res.scaler.transform(m.features.values));
  std::vector<Matrix> fit_parts, held_parts;
  for (std::size_t k = 0; k < res.modes.size(); ++k) {
    if (!res.modes[k].healthy) continue;
    const Matrix& z = z_modes[k];
    const auto held = static_cast<Index>(std::floor(config.features.holdout_fraction * static_cast<double>(z.rows())));
    fit_parts.push_back(z.topRows(z.rows() - held));
    held_parts.push_back(z.bottomRows(held));
  }
  const Matrix z_held = vstack(held_parts, d);
  res.mahalanobis_false_alarm =
      z_held.rows() > 0 ? features::false_alarm_rate(features::MahalanobisModel::fit(vstack(fit_parts, d)), z_held,
                                                      config.features.mahalanobis_level)
                        : res.mahalanobis_false_alarm_in_sample;

  for (std::size_t k = 0; k < res.modes.size(); ++k) {
    auto& m = res.modes[k];
    m.pca_scores = res.pca.transform(z_modes[k]).leftCols(pcs);
    // The baseline of §4 as a health indicator: peak_to_peak = max − min makes the paper's eight
    // features exactly collinear, so the Gaussian is the regularised one of features/mahalanobis.hpp.
    m.mahalanobis_exceedance =
        features::exceedance_rate(res.mahalanobis.squared_distance(z_modes[k]), res.mahalanobis_threshold);
  }
  const Matrix healthy_scores = stack(res.modes, true, [](const ModeResult& m) -> const Matrix& { return m.pca_scores; });
  res.pca_gaussian = features::MahalanobisModel::fit(healthy_scores);
}

/// Indicator `i` on every mode: HI per window, reference from the healthy windows (Eq. 6),
/// Normalized-RUL per window and of the mode median (Eqs. 4-5), quality metrics across the modes.
void score_indicator(const Config& config, Results& res, std::size_t i) {
  auto& fit = res.indicators[i];
  for (auto& m : res.modes) {
    m.indicators.resize(i + 1);
    m.indicators[i].hi = fit.model->evaluate(m.features.values);
  }
  const auto hi_of = [i](const ModeResult& m) -> const Vector& { return m.indicators[i].hi; };
  fit.reference = health::HealthReference::from_healthy(stack(res.modes, true, hi_of), config.health.k_sigma);
  std::vector<int> labels, order, healthy_modes;
  for (std::size_t k = 0; k < res.modes.size(); ++k) {
    auto& m = res.modes[k];
    auto& track = m.indicators[i];
    track.rul = fit.reference.normalized_rul(track.hi);
    track.median_hi = health::median(track.hi);
    track.mode_rul = fit.reference.normalized_rul(track.median_hi);
    labels.insert(labels.end(), static_cast<std::size_t>(track.hi.size()), static_cast<int>(k));
    order.push_back(static_cast<int>(k));
    if (m.healthy) healthy_modes.push_back(static_cast<int>(k));
  }
  if (res.modes.size() >= 2 && healthy_modes.size() < res.modes.size())
    fit.quality = health::quality_metrics(stack(res.modes, false, hi_of), labels, order, healthy_modes);
}

/// §5: GMM-NLL (K by BIC) and Mahalanobis indicators, references (Eq. 6), Normalized-RUL (Eq. 5).
void health_stage(const Config& config, Results& res) {
  const Matrix healthy = stack(res.modes, true, [](const ModeResult& m) -> const Matrix& { return m.features.values; });
  health::GmmNllOptions gopt;
  gopt.standardize = true;
  gopt.n_components = 0;
  gopt.select = config.health.gmm;
  gopt.select.fit.threads = config.threads;
  auto gmm_hi = std::make_shared<const health::GmmNllIndicator>(health::GmmNllIndicator::fit(healthy, gopt));
  res.selection = *gmm_hi->selection();
  res.gmm = gmm_hi->model();
  // The §4 Gaussian (fitted on the same standardised healthy windows) as an indicator: the same
  // mean, covariance and scaler, so that its D² are exactly those of features_stage.
  auto maha_hi = std::make_shared<const health::MahalanobisIndicator>(res.mahalanobis.mean(),
                                                                      res.mahalanobis.covariance(), res.scaler);
  res.indicators = {{gmm_hi, "gmm", "GMM-NLL", {}, {}}, {maha_hi, "mahalanobis", "Mahalanobis D^2", {}, {}}};
  for (std::size_t i = 0; i < res.indicators.size(); ++i) score_indicator(config, res, i);
}

/// §6 input side: per-window CWT frames over each mode's whole kept signal.
void cwt_stage(const Config& config, double fs, Results& res, const ProgressCallback& progress) {
  const auto& p = config.prognostics;
  auto options = p.cwt;
  options.sampling_rate = fs;
  options.threads = static_cast<Index>(config.threads);
  const auto offset = config.features.windows.offset;
  std::map<Index, cwt::Cwt<double>> transforms;  // one plan per distinct signal length
  std::size_t done = 0;
  for (auto& m : res.modes) {
    const Index n = m.alpha.size() - offset;
    auto it = transforms.find(n);
    if (it == transforms.end())
      it = transforms.emplace(n, cwt::Cwt<double>::from_frequency_range(n, p.fmin, p.fmax, p.voices, options)).first;
    const auto frames = it->second.frames(m.alpha.tail(n), {.window_length = config.features.windows.length,
                                                            .hop = config.features.windows.hop,
                                                            .multirate = p.multirate});
    m.frames = frames.values;
    res.frequencies = frames.frequencies;
    // Frames and feature windows tile the same samples; keep the common count.
    const Index rows = std::min(m.frames.rows(), m.features.rows());
    m.frames.conservativeResize(rows, Eigen::NoChange);
    report(progress, "cwt", ++done, res.modes.size());
  }
}

template <class Scalar>
void train_and_predict(const Config& config, Results& res, const lstm::SequenceSet& all, const lstm::Split& split,
                       const ProgressCallback& progress) {
  const auto& p = config.prognostics;
  auto model_config = p.model;
  model_config.input_size = all.feature_count();
  lstm::Model<Scalar> model(model_config, p.model_seed);
  auto train_options = p.train;
  const std::size_t max_epochs = train_options.max_epochs;
  train_options.on_epoch = [&](const lstm::EpochReport& e) { report(progress, "lstm", e.epoch, max_epochs); };
  res.training = lstm::train(model, all.subset(split.train), all.subset(split.validation), train_options);
  res.history = res.training.history;
  report(progress, "lstm", res.history.size(), res.history.size());  // stage finished (early stopping ends before max)
  const Vector predicted = model.predict(all);
  const auto test = all.subset(split.test);
  const Vector test_pred = model.predict(test);
  const Vector test_true = test.targets();
  res.test_rmse = prognostics::rmse(test_pred, test_true);
  res.test_mae = prognostics::mae(test_pred, test_true);
  std::vector<int> role(static_cast<std::size_t>(all.size()), 0);
  for (const Index i : split.validation) role[static_cast<std::size_t>(i)] = 1;
  for (const Index i : split.test) role[static_cast<std::size_t>(i)] = 2;
  // Sequences were appended mode after mode; hand each mode its slice.
  Index first = 0;
  for (auto& m : res.modes) {
    const Index count = m.sequence_target.size();
    m.sequence_prediction = predicted.segment(first, count);
    m.sequence_split.assign(role.begin() + first, role.begin() + first + count);
    m.median_prediction = health::median(m.sequence_prediction);
    std::vector<double> test_values;
    for (Index i = 0; i < count; ++i)
      if (m.sequence_split[static_cast<std::size_t>(i)] == 2) test_values.push_back(m.sequence_prediction[i]);
    m.median_test_prediction =
        test_values.empty() ? m.median_prediction
                            : health::median(Eigen::Map<const Vector>(test_values.data(), static_cast<Index>(test_values.size())));
    first += count;
  }
  res.lstm = std::move(model);
  res.lstm_trained = true;
}

/// §6: sequences of frames → targets from §5 → chronological split → LSTM.
void lstm_stage(const Config& config, Results& res, const ProgressCallback& progress) {
  const auto& p = config.prognostics;
  lstm::SequenceSet all(res.modes.front().frames.cols());
  for (std::size_t k = 0; k < res.modes.size(); ++k) {
    auto& m = res.modes[k];
    const Vector targets = m.indicators[Results::primary].rul.head(m.frames.rows());
    const auto seqs = lstm::make_sequences(m.frames, targets, p.sequences, static_cast<int>(k));
    m.sequence_target = seqs.targets();
    m.sequence_start = Vector::LinSpaced(seqs.size(), 0.0, static_cast<double>((seqs.size() - 1) * p.sequences.stride));
    all.append(seqs);
  }
  const auto split = lstm::chronological_split(all, p.split);
  res.train_sequences = static_cast<Index>(split.train.size());
  res.validation_sequences = static_cast<Index>(split.validation.size());
  res.test_sequences = static_cast<Index>(split.test.size());
  PHM_CHECK(!split.train.empty() && !split.test.empty(), "phm::pipeline::run",
            "the split leaves no training or no test sequences (", split.train.size(), " train, ", split.test.size(),
            " test); use longer signals or other lstm fractions");
  if (p.single_precision) train_and_predict<float>(config, res, all, split, progress);
  else train_and_predict<double>(config, res, all, split, progress);
}

}  // namespace

std::size_t Results::indicator_index(std::string_view name) const {
  for (std::size_t i = 0; i < indicators.size(); ++i)
    if (indicators[i].tag == name || (indicators[i].model && indicators[i].model->name() == name)) return i;
  phm::detail::raise<invalid_argument>("phm::pipeline::Results::indicator_index", ": no indicator named '", name, "'");
}

Results run(const Config& config, const ProgressCallback& progress) {
  const auto start = Clock::now();
  Results res;
  res.config = config;

  auto t = Clock::now();
  double fs = config.simulation.scenario.sample_rate;
  if (config.input) {
    load_input(*config.input, res.modes);
    fs = config.input->sample_rate;
  } else {
    simulate(config, res.modes, progress);
  }
  PHM_CHECK(!res.modes.empty(), "phm::pipeline::run", "no modes to process");
  PHM_CHECK(std::any_of(res.modes.begin(), res.modes.end(), [](const ModeResult& m) { return m.healthy; }),
            "phm::pipeline::run", "no healthy mode: mark at least one mode (or input label) as healthy");
  res.times.simulate = seconds_since(t);

  t = Clock::now();
  features_stage(config, fs, res);
  res.times.features = seconds_since(t);
  report(progress, "features", 1, 1);

  t = Clock::now();
  health_stage(config, res);
  res.times.gmm_health = seconds_since(t);
  report(progress, "gmm", 1, 1);

  t = Clock::now();
  cwt_stage(config, fs, res, progress);
  res.times.cwt = seconds_since(t);

  if (config.run_lstm) {
    t = Clock::now();
    lstm_stage(config, res, progress);
    res.times.lstm = seconds_since(t);
  }
  res.times.total = seconds_since(start);
  return res;
}

}  // namespace phm::pipeline
