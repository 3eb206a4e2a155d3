// Tables and model files of a report, from pipeline::Results (include/phm/pipeline/artifacts.hpp).
#include <phm/pipeline/artifacts.hpp>

#include "detail/stack_modes.hpp"

#include <cmath>

namespace phm::pipeline {

namespace {

/// The per-mode vectors `get(m)` one after another, with the mode name on each row if `names`.
template <class Get>
Vector concat_modes(const Results& r, std::vector<std::string>* names, Get get) {
  return detail::stack_modes(r.modes, false, get, names);
}

/// A numeric column `name` holding field(row) for every row of `rows`, in order.
template <class Row, class Field>
void add_field_column(io::Table& table, const std::string& name, const std::vector<Row>& rows, Field field) {
  Vector v(static_cast<Index>(rows.size()));
  for (std::size_t i = 0; i < rows.size(); ++i) v[static_cast<Index>(i)] = field(rows[i]);
  table.add_column(name, v);
}

}  // namespace

double sample_rate(const Results& r) {
  return r.config.input ? r.config.input->sample_rate : r.config.simulation.scenario.sample_rate;
}

double window_hop_seconds(const Results& r) { return static_cast<double>(r.config.features.windows.hop) / sample_rate(r); }

io::Table signals_table(const Results& r) {
  io::Table s;
  std::vector<std::string> mode;
  const Vector t = concat_modes(r, &mode, [](const ModeResult& m) -> const Vector& { return m.t; });
  s.add_column("mode", mode);
  s.add_column("t", t);
  s.add_column("alpha", concat_modes(r, nullptr, [](const ModeResult& m) -> const Vector& { return m.alpha; }));
  return s;
}

io::Table features_table(const Results& r) {
  io::Table f;
  std::vector<std::string> mode;
  Index n = 0;
  for (const auto& m : r.modes) n += m.features.rows();
  Matrix values(n, static_cast<Index>(r.feature_names.size()));
  Vector start(n);
  Index at = 0;
  for (const auto& m : r.modes) {
    const Index k = m.features.rows();
    mode.insert(mode.end(), static_cast<std::size_t>(k), m.name);
    values.middleRows(at, k) = m.features.values;
    for (Index i = 0; i < k; ++i) start[at + i] = m.t[m.features.starts[static_cast<std::size_t>(i)]];
    at += k;
  }
  f.add_column("mode", mode);
  f.add_column("t_start", start);
  f.add_columns(r.feature_names, values);
  for (std::size_t i = 0; i < r.indicators.size(); ++i)
    f.add_column("hi_" + r.indicators[i].tag,
                 concat_modes(r, nullptr, [i](const ModeResult& m) -> const Vector& { return m.indicators[i].hi; }));
  for (std::size_t i = 0; i < r.indicators.size(); ++i)
    f.add_column("rul_" + r.indicators[i].tag,
                 concat_modes(r, nullptr, [i](const ModeResult& m) -> const Vector& { return m.indicators[i].rul; }));
  return f;
}

io::Table mode_table(const Results& r) {
  io::Table t;
  std::vector<std::string> names, healthy;
  const auto n = static_cast<Index>(r.modes.size());
  const double nan = std::nan("");
  Vector windows(n), exceed(n), pred(n), pred_test(n), target(n);
  Matrix median_hi(n, static_cast<Index>(r.indicators.size())), mode_rul(median_hi.rows(), median_hi.cols());
  for (Index k = 0; k < n; ++k) {
    const auto& m = r.modes[static_cast<std::size_t>(k)];
    names.push_back(m.name);
    healthy.push_back(m.healthy ? "true" : "false");
    windows[k] = static_cast<double>(m.features.rows());
    for (std::size_t i = 0; i < r.indicators.size(); ++i) {
      median_hi(k, static_cast<Index>(i)) = m.indicators[i].median_hi;
      mode_rul(k, static_cast<Index>(i)) = m.indicators[i].mode_rul;
    }
    exceed[k] = m.mahalanobis_exceedance;
    pred[k] = r.lstm_trained ? m.median_prediction : nan;
    pred_test[k] = r.lstm_trained ? m.median_test_prediction : nan;
    target[k] = m.sequence_target.size() ? health::median(m.sequence_target) : nan;
  }
  t.add_column("mode", names);
  t.add_column("healthy", healthy);
  t.add_column("windows", windows);
  for (std::size_t i = 0; i < r.indicators.size(); ++i) {
    t.add_column("median_hi_" + r.indicators[i].tag, median_hi.col(static_cast<Index>(i)));
    t.add_column("normalized_rul_" + r.indicators[i].tag, mode_rul.col(static_cast<Index>(i)));
  }
  t.add_column("mahalanobis_exceedance", exceed);
  t.add_column("median_target", target);
  t.add_column("median_prediction", pred);
  t.add_column("median_test_prediction", pred_test);
  return t;
}

io::Table bic_table(const Results& r) {
  io::Table b;
  const auto& rows = r.selection.candidates;
  std::vector<std::string> type;
  for (const auto& c : rows) type.emplace_back(gmm::to_string(c.covariance_type));
  b.add_column("covariance_type", type);
  using C = gmm::Candidate;
  add_field_column(b, "components", rows, [](const C& c) { return static_cast<double>(c.n_components); });
  add_field_column(b, "bic", rows, [](const C& c) { return c.ok ? c.bic : std::nan(""); });
  add_field_column(b, "aic", rows, [](const C& c) { return c.ok ? c.aic : std::nan(""); });
  add_field_column(b, "mean_log_likelihood", rows, [](const C& c) { return c.ok ? c.lower_bound : std::nan(""); });
  return b;
}

io::Table predictions_table(const Results& r) {
  io::Table p;
  if (!r.lstm_trained) return p;
  std::vector<std::string> mode, split;
  Index n = 0;
  for (const auto& m : r.modes) n += m.sequence_target.size();
  Vector t0(n);
  Index at = 0;
  static const char* split_names[] = {"train", "validation", "test"};
  const double dt_window = window_hop_seconds(r);
  for (const auto& m : r.modes) {
    for (Index i = 0; i < m.sequence_target.size(); ++i, ++at) {
      mode.push_back(m.name);
      split.emplace_back(split_names[m.sequence_split[static_cast<std::size_t>(i)]]);
      t0[at] = m.t[0] + m.sequence_start[i] * dt_window;
    }
  }
  p.add_column("mode", mode);
  p.add_column("t_start", t0);
  p.add_column("split", split);
  p.add_column("target", concat_modes(r, nullptr, [](const ModeResult& m) -> const Vector& { return m.sequence_target; }));
  p.add_column("prediction",
               concat_modes(r, nullptr, [](const ModeResult& m) -> const Vector& { return m.sequence_prediction; }));
  return p;
}

io::Table history_table(const Results& r) {
  io::Table h;
  if (!r.lstm_trained) return h;
  using E = lstm::EpochReport;
  add_field_column(h, "epoch", r.history, [](const E& e) { return static_cast<double>(e.epoch); });
  add_field_column(h, "train_loss", r.history, [](const E& e) { return e.train_loss; });
  add_field_column(h, "validation_loss", r.history, [](const E& e) { return e.validation_loss; });
  add_field_column(h, "gradient_norm", r.history, [](const E& e) { return e.gradient_norm; });
  return h;
}

nlohmann::json timings_json(const Results& r) {
  const auto& best = r.selection.candidates[r.selection.best];
  return {{"simulate", r.times.simulate},
          {"features", r.times.features},
          {"gmm_health", r.times.gmm_health},
          {"cwt", r.times.cwt},
          {"lstm", r.times.lstm},
          {"total", r.times.total},
          {"gmm_components", best.n_components},
          {"lstm_epochs", r.history.size()},
          {"test_rmse", r.test_rmse},
          {"test_mae", r.test_mae}};
}

std::vector<ModelFile> model_files(const Results& r) {
  std::vector<ModelFile> files;
  for (const auto& fit : r.indicators) {
    nlohmann::json doc = fit.model->to_json();
    doc["columns"] = r.feature_names;
    files.push_back({fit.tag + "_indicator.json", std::move(doc)});
  }
  if (const auto* f = std::get_if<lstm::Model<float>>(&r.lstm)) files.push_back({"lstm_weights.json", lstm::to_json(*f)});
  if (const auto* d = std::get_if<lstm::Model<double>>(&r.lstm)) files.push_back({"lstm_weights.json", lstm::to_json(*d)});
  return files;
}

Vector predict(const TrainedLstm& model, const lstm::SequenceSet& sequences) {
  if (const auto* f = std::get_if<lstm::Model<float>>(&model)) return f->predict(sequences);
  if (const auto* d = std::get_if<lstm::Model<double>>(&model)) return d->predict(sequences);
  phm::detail::raise<invalid_argument>("phm::pipeline::predict", ": the LSTM was not trained");
}

}  // namespace phm::pipeline
