// Paper §6: continuous Normalized-RUL from CWT scalogram frames with an LSTM (Fig. 8).
//
//   build/examples/section6_cwt_lstm [output_dir] [--double]
//
// Stages §3–§5 and the CWT frames come from phm::pipeline (the reference scenario of SPEC.md:
// modes M0–M9, 20 s at 1 kHz, α noise σ = 1, GMM-NLL health indicator, Normalized-RUL per
// window, analytic Morlet CWT 2–400 Hz, 8 voices per octave, one frame of mean log(1 + |W|) per
// 0.1 s window). The §6 stage is written out here with phm::lstm, step by step:
//   1. sequences of 10 consecutive frames per mode, target = median per-window Normalized-RUL;
//   2. chronological split per mode: first 70 % (its last 15 % validation), last 30 % test;
//   3. LSTM(F, 32) + dense(1) + sigmoid, MSE, Adam 1e-3, batch 32, ≤ 60 epochs, clip 1.0,
//      early stopping (patience 10) with best weights, seed 42 — in float unless --double;
//   4. predictions of every sequence of every mode; test RMSE/MAE; per-mode medians next to §5's
//      mode-level Normalized-RUL.
// Writes to output_dir (default section6_output): section6_predictions.csv (mode, sequence start
// time, split, target, prediction), section6_history.csv, section6_lstm.json (PyTorch state_dict
// names), section6_summary.json and section6_fig8_rul.png (if gnuplot is installed).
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

struct Outcome {
  lstm::TrainResult training;
  Vector predicted;  // every sequence, in set order
  nlohmann::json weights;
};

template <class Scalar>
Outcome fit_and_predict(const lstm::SequenceSet& all, const lstm::Split& split) {
  lstm::Model<Scalar> model({.input_size = all.feature_count(), .hidden_size = 32, .num_layers = 1}, 42);
  lstm::TrainOptions options;  // SPEC defaults: batch 32, <= 60 epochs, Adam 1e-3, clip 1.0, seed 42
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

int run(const std::filesystem::path& out, bool use_double) {
  std::filesystem::create_directories(out);
  auto config = phm::pipeline::paper_config();
  config.run_lstm = false;  // §3–§5 and the CWT frames only; §6 is below
  std::fprintf(stderr, "[pipeline] simulating M0-M9, features, GMM health indicator, CWT frames ...\n");
  const auto res = phm::pipeline::run(config);
  std::fprintf(stderr, "[pipeline] simulate %.2f s, features %.2f s, gmm+health %.2f s, cwt %.2f s\n",
               res.times.simulate, res.times.features, res.times.gmm_health, res.times.cwt);

  // 1. Sequences, mode by mode (group = mode index).
  const auto t0 = std::chrono::steady_clock::now();
  const lstm::SequenceOptions seq_options{};  // 10 frames, stride 1, median target
  lstm::SequenceSet all;
  std::vector<Index> first_of_mode;
  for (std::size_t k = 0; k < res.modes.size(); ++k) {
    const auto& m = res.modes[k];
    first_of_mode.push_back(all.size());
    all.append(lstm::make_sequences(m.frames, m.rul_gmm.head(m.frames.rows()), seq_options, static_cast<int>(k)));
  }
  first_of_mode.push_back(all.size());
  // 2. Chronological split within every mode.
  const auto split = lstm::chronological_split(all);
  // 3.-4. Train and predict.
  const Outcome o = use_double ? fit_and_predict<double>(all, split) : fit_and_predict<float>(all, split);
  const double lstm_seconds = seconds_since(t0);

  std::vector<int> role(static_cast<std::size_t>(all.size()), 0);
  for (const Index i : split.validation) role[static_cast<std::size_t>(i)] = 1;
  for (const Index i : split.test) role[static_cast<std::size_t>(i)] = 2;
  Vector test_pred(static_cast<Index>(split.test.size())), test_true(test_pred.size());
  for (std::size_t j = 0; j < split.test.size(); ++j) {
    test_pred[static_cast<Index>(j)] = o.predicted[split.test[j]];
    test_true[static_cast<Index>(j)] = all.target(split.test[j]);
  }
  const double rmse = phm::prognostics::rmse(test_pred, test_true);
  const double mae = phm::prognostics::mae(test_pred, test_true);

  // Tables and the Fig. 8 panels.
  const double window_seconds = 0.1;  // 100 samples at 1 kHz (SPEC)
  const double t_first = res.modes.front().t.size() > 0 ? res.modes.front().t[0] : 0.0;
  phm::io::Table table;
  std::vector<std::string> mode_col, split_col;
  Vector start(all.size()), target(all.size());
  std::vector<phm::plot::Panel> panels;
  nlohmann::json modes = nlohmann::json::array();
  std::printf("%-4s %10s %14s %14s %14s %12s\n", "mode", "sequences", "§5 mode RUL", "median target",
              "median pred.", "test median");
  for (std::size_t k = 0; k < res.modes.size(); ++k) {
    const auto& m = res.modes[k];
    const Index first = first_of_mode[k], count = first_of_mode[k + 1] - first;
    phm::plot::Series tgt{"target (median Normalized-RUL of the 10 windows)", {}, {}, "lines lw 2 lc rgb 'black'"};
    phm::plot::Series fit{"prediction (train/validation)", {}, {}, "points pt 7 ps 0.4 lc rgb 'blue'"};
    phm::plot::Series tst{"prediction (test)", {}, {}, "points pt 7 ps 0.4 lc rgb 'red'"};
    std::vector<double> test_values;
    for (Index i = 0; i < count; ++i) {
      const Index n = first + i;
      const double t = t_first + static_cast<double>(i) * window_seconds;  // start of the sequence [s]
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
                m.mode_rul_gmm, med_target, med_pred, med_test);
    modes.push_back({{"mode", m.name},
                     {"mode_rul_section5", m.mode_rul_gmm},
                     {"median_target", med_target},
                     {"median_prediction", med_pred},
                     {"median_test_prediction", med_test}});
    panels.push_back(phm::plot::Figure{m.name + ": predicted vs target Normalized-RUL", "time [s]", "Normalized-RUL",
                                       {tgt, fit, tst}, false, "set yrange [-0.05:1.05]; set key bottom left"});
  }
  std::printf("test RMSE %.4f, test MAE %.4f over %zu test sequences (%zu train, %zu validation)\n", rmse, mae,
              split.test.size(), split.train.size(), split.validation.size());
  std::printf("LSTM stage (%s): %zu epochs, best epoch %zu, %.2f s (CWT frames before it: %.2f s)\n",
              use_double ? "double" : "float", o.training.history.size(), o.training.best_epoch, lstm_seconds,
              res.times.cwt);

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
                       {"seconds_lstm", lstm_seconds},
                       {"seconds_cwt", res.times.cwt},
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
    bool use_double = false;
    for (int i = 1; i < argc; ++i) {
      if (std::strcmp(argv[i], "--double") == 0) use_double = true;
      else out = argv[i];
    }
    return run(out, use_double);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "section6_cwt_lstm: error: %s\n", e.what());
    return 1;
  }
}
