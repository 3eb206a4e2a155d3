// Paper §6: continuous Normalized-RUL from CWT scalogram frames with an LSTM (Fig. 8).
//
//   build/examples/section6_cwt_lstm [output_dir] [--double] [--seed N] [--write-sequences]
//
// The inputs come from phm::pipeline (run without its LSTM stage) on the reference scenario (docs/reference_scenario.md):
// phm::dynamics (modes M0–M9, 20 s at 1 kHz, transient 1 s dropped, α noise σ = 1, seed 42),
// phm::features (8 time-domain features per 100-sample window), phm::health (GMM-NLL health
// indicator, K by BIC, fitted on M0–M2; Normalized-RUL per window, Eq. 5–6) and phm::cwt
// (analytic Morlet, 2–400 Hz, 8 voices per octave, one frame of mean log(1 + |W|) per window,
// over each mode's whole kept signal). The §6 stage is then, step by step, with phm::lstm:
//   1. sequences of 10 consecutive frames per mode, target = median per-window Normalized-RUL;
//   2. chronological split per mode: first 70 % (its last 15 % validation), last 30 % test;
//   3. LSTM(F, 32) + dense(1) + sigmoid, MSE, Adam 1e-3, batch 32, ≤ 60 epochs, clip 1.0,
//      early stopping (patience 10) with best weights, seed 42 — in float unless --double;
//   4. predictions of every sequence of every mode; test RMSE/MAE; per-mode medians next to §5's
//      mode-level Normalized-RUL.
// Writes to output_dir (default section6_output): section6_predictions.csv (mode, sequence start
// time, split, target, prediction), section6_history.csv, section6_lstm.json (PyTorch state_dict
// names), section6_summary.json and section6_fig8_rul.png (if gnuplot is installed); with
// --write-sequences also section6_sequences.csv (the `phm lstm` sequence layout, with the split
// column; ~20 MB) so that other trainers (bench/peers/lstm_section6_peer.py) see the same data.
// --seed N changes the initialisation and shuffling seeds (default 42).
#include "common/gnuplot.hpp"

#include <phm/io.hpp>
#include <phm/lstm.hpp>
#include <phm/pipeline.hpp>
#include <phm/prognostics.hpp>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace lstm = phm::lstm;
using phm::Index;
using phm::Vector;

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// One mode through §3–§5 and the CWT.
struct Mode {
  std::string name;
  double t_first = 0;   // time of the first kept sample [s]
  phm::Matrix frames;   // windows x scales
  Vector rul;           // per-window Normalized-RUL (Eq. 5)
  double mode_rul = 0;  // Eq. 5 of the mode's median HI (§5's mode-level value)
};

// §3–§5 and the CWT frames come from phm::pipeline (the same code as `phm reproduce`); this
// example does §6 by hand with the phm::lstm API.
std::vector<Mode> sections_3_to_5(double& cwt_seconds) {
  auto config = phm::pipeline::paper_config();  // the reference scenario (docs/reference_scenario.md)
  config.run_lstm = false;
  std::fprintf(stderr, "[pipeline] simulate M0-M9, features, GMM-NLL, CWT frames ...\n");
  const auto results = phm::pipeline::run(config);
  cwt_seconds = results.times.cwt;
  std::vector<Mode> modes;
  for (const auto& r : results.modes) {
    Mode m;
    m.name = r.name;
    m.t_first = r.t.size() > 0 ? r.t[0] : 0.0;
    m.frames = r.frames;                           // windows x scales
    m.rul = r.indicators[phm::pipeline::Results::primary].rul.head(r.frames.rows());  // per-window Eq. 5
    m.mode_rul = r.indicators[phm::pipeline::Results::primary].mode_rul;  // Eq. 5 of the mode median
    modes.push_back(std::move(m));
  }
  return modes;
}

struct Outcome {
  lstm::TrainResult training;
  Vector predicted;  // every sequence, in set order
  nlohmann::json weights;
};

template <class Scalar>
Outcome fit_and_predict(const lstm::SequenceSet& all, const lstm::Split& split, std::uint64_t seed) {
  lstm::Model<Scalar> model({.input_size = all.feature_count(), .hidden_size = 32, .num_layers = 1}, seed);
  lstm::TrainOptions options;  // reference scenario defaults: batch 32, <= 60 epochs, Adam 1e-3, clip 1.0, patience 10
  options.seed = seed;
  options.on_epoch = [](const lstm::EpochReport& e) {
    std::fprintf(stderr, "\r[lstm] epoch %2zu  train %.5f  validation %.5f%s", e.epoch, e.train_loss,
                 e.validation_loss, e.improved ? " *" : "  ");
  };
  Outcome out;
  out.training = lstm::train(model, all.subset(split.train), all.subset(split.validation), options);
  std::fputc('\n', stderr);
  out.predicted = model.predict(all);
  out.weights = lstm::to_json(model);
  return out;
}

void write_sequences(const std::filesystem::path& path, const lstm::SequenceSet& all, const std::vector<int>& role) {
  std::string text = "sequence,group,target,split";
  for (Index j = 0; j < all.feature_count(); ++j) {
    text.append(",f");
    text.append(std::to_string(j));
  }
  text.push_back('\n');
  const char* names[] = {"train", "validation", "test"};
  for (Index n = 0; n < all.size(); ++n) {
    const auto frames = all.frames(n);
    std::string head = std::to_string(n);
    head.push_back(',');
    head.append(std::to_string(all.group(n)));
    head.push_back(',');
    head.append(phm::io::format_number(all.target(n)));
    head.push_back(',');
    head.append(names[role[static_cast<std::size_t>(n)]]);
    for (Index t = 0; t < frames.rows(); ++t) {
      text.append(head);
      for (Index j = 0; j < frames.cols(); ++j) {
        text.push_back(',');
        text.append(phm::io::format_number(frames(t, j)));
      }
      text.push_back('\n');
    }
  }
  phm::io::write_file_atomic(path, text);
}

int run(const std::filesystem::path& out, bool use_double, std::uint64_t seed, bool dump) {
  std::filesystem::create_directories(out);
  double cwt_seconds = 0;
  const auto res_modes = sections_3_to_5(cwt_seconds);

  // 1. Sequences, mode by mode (group = mode index).
  const auto t0 = std::chrono::steady_clock::now();
  const lstm::SequenceOptions seq_options{};  // 10 frames, stride 1, median target
  lstm::SequenceSet all;
  std::vector<Index> first_of_mode;
  for (std::size_t k = 0; k < res_modes.size(); ++k) {
    const auto& m = res_modes[k];
    first_of_mode.push_back(all.size());
    all.append(lstm::make_sequences(m.frames, m.rul, seq_options, static_cast<int>(k)));
  }
  first_of_mode.push_back(all.size());
  // 2. Chronological split within every mode.
  const auto split = lstm::chronological_split(all);
  // 3.-4. Train and predict.
  const Outcome o = use_double ? fit_and_predict<double>(all, split, seed) : fit_and_predict<float>(all, split, seed);
  const double lstm_seconds = seconds_since(t0);

  std::vector<int> role(static_cast<std::size_t>(all.size()), 0);
  for (const Index i : split.validation) role[static_cast<std::size_t>(i)] = 1;
  for (const Index i : split.test) role[static_cast<std::size_t>(i)] = 2;
  if (dump) write_sequences(out / "section6_sequences.csv", all, role);
  Vector test_pred(static_cast<Index>(split.test.size())), test_true(test_pred.size());
  for (std::size_t j = 0; j < split.test.size(); ++j) {
    test_pred[static_cast<Index>(j)] = o.predicted[split.test[j]];
    test_true[static_cast<Index>(j)] = all.target(split.test[j]);
  }
  const double rmse = phm::prognostics::rmse(test_pred, test_true);
  const double mae = phm::prognostics::mae(test_pred, test_true);

  // Tables and the Fig. 8 panels.
  const double window_seconds = 0.1;  // 100 samples at 1 kHz (docs/reference_scenario.md)
  phm::io::Table table;
  std::vector<std::string> mode_col, split_col;
  Vector start(all.size()), target(all.size());
  std::vector<phm::plot::Panel> panels;
  nlohmann::json modes = nlohmann::json::array();
  std::printf("%-4s %10s %14s %14s %14s %12s\n", "mode", "sequences", "§5 mode RUL", "median target",
              "median pred.", "test median");
  for (std::size_t k = 0; k < res_modes.size(); ++k) {
    const auto& m = res_modes[k];
    const Index first = first_of_mode[k], count = first_of_mode[k + 1] - first;
    phm::plot::Series tgt{"target (median Normalized-RUL of the 10 windows)", {}, {}, "lines lw 2 lc rgb 'black'"};
    phm::plot::Series fit{"prediction (train/validation)", {}, {}, "points pt 7 ps 0.4 lc rgb 'blue'"};
    phm::plot::Series tst{"prediction (test)", {}, {}, "points pt 7 ps 0.4 lc rgb 'red'"};
    std::vector<double> test_values;
    for (Index i = 0; i < count; ++i) {
      const Index n = first + i;
      const double t = m.t_first + static_cast<double>(i) * window_seconds;  // start of the sequence [s]
      mode_col.push_back(m.name);
      split_col.push_back(role[static_cast<std::size_t>(n)] == 0 ? "train"
                          : role[static_cast<std::size_t>(n)] == 1 ? "validation"
                                                                   : "test");
      start[n] = t;
      target[n] = all.target(n);
      tgt.x.push_back(t);
      tgt.y.push_back(all.target(n));
      auto& s = role[static_cast<std::size_t>(n)] == 2 ? tst : fit;
      s.x.push_back(t);
      s.y.push_back(o.predicted[n]);
      if (role[static_cast<std::size_t>(n)] == 2) test_values.push_back(o.predicted[n]);
    }
    const double med_pred = phm::health::median(o.predicted.segment(first, count));
    const double med_target = phm::health::median(all.targets().segment(first, count));
    const double med_test = phm::health::median(
        Eigen::Map<const Vector>(test_values.data(), static_cast<Index>(test_values.size())));
    std::printf("%-4s %10td %14.3f %14.3f %14.3f %12.3f\n", m.name.c_str(), static_cast<std::ptrdiff_t>(count),
                m.mode_rul, med_target, med_pred, med_test);
    modes.push_back({{"mode", m.name},
                     {"mode_rul_section5", m.mode_rul},
                     {"median_target", med_target},
                     {"median_prediction", med_pred},
                     {"median_test_prediction", med_test}});
    panels.push_back(phm::plot::Figure{m.name + ": predicted vs target Normalized-RUL", "time [s]", "Normalized-RUL",
                                       {tgt, fit, tst}, false, "set yrange [-0.05:1.05]; set key inside bottom left font ',8'"});
  }
  std::printf("test RMSE %.4f, test MAE %.4f over %zu test sequences (%zu train, %zu validation)\n", rmse, mae,
              split.test.size(), split.train.size(), split.validation.size());
  std::printf("LSTM stage (%s): %zu epochs, best epoch %zu, %.2f s (CWT frames before it: %.2f s)\n",
              use_double ? "double" : "float", o.training.history.size(), o.training.best_epoch, lstm_seconds,
              cwt_seconds);

  table.add_column("mode", mode_col);
  table.add_column("start_s", start);
  table.add_column("split", split_col);
  table.add_column("target", target);
  table.add_column("predicted", o.predicted);
  phm::io::write_csv(out / "section6_predictions.csv", table);
  phm::io::Table history;
  Vector ep(static_cast<Index>(o.training.history.size())), tl(ep.size()), vl(ep.size());
  for (std::size_t e = 0; e < o.training.history.size(); ++e) {
    ep[static_cast<Index>(e)] = static_cast<double>(o.training.history[e].epoch);
    tl[static_cast<Index>(e)] = o.training.history[e].train_loss;
    vl[static_cast<Index>(e)] = o.training.history[e].validation_loss;
  }
  history.add_column("epoch", ep);
  history.add_column("train_loss", tl);
  history.add_column("validation_loss", vl);
  phm::io::write_csv(out / "section6_history.csv", history);
  phm::io::write_json(out / "section6_lstm.json", o.weights);
  phm::io::write_json(out / "section6_summary.json",
                      {{"format", "phm.section6"},
                       {"version", 1},
                       {"test_rmse", rmse},
                       {"test_mae", mae},
                       {"epochs", o.training.history.size()},
                       {"best_epoch", o.training.best_epoch},
                       {"best_validation_loss", o.training.best_validation_loss},
                       {"precision", use_double ? "double" : "float"},
                       {"seed", seed},
                       {"seconds_lstm", lstm_seconds},
                       {"seconds_cwt", cwt_seconds},
                       {"modes", modes}});
  std::string error;
  if (!phm::plot::render_png(panels, out / "section6_fig8_rul.png", 1000, 300, &error))
    std::printf("figure skipped: %s\n", error.c_str());
  std::printf("wrote %s\n", out.string().c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::filesystem::path out = "section6_output";
    bool use_double = false, dump = false;
    std::uint64_t seed = 42;
    for (int i = 1; i < argc; ++i) {
      if (std::strcmp(argv[i], "--double") == 0) use_double = true;
      else if (std::strcmp(argv[i], "--write-sequences") == 0) dump = true;
      else if (std::strcmp(argv[i], "--seed") == 0 && i + 1 < argc) seed = std::stoull(argv[++i]);
      else out = argv[i];
    }
    return run(out, use_double, seed, dump);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "section6_cwt_lstm: error: %s\n", e.what());
    return 1;
  }
}
