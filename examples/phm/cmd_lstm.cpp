// `phm lstm train` and `phm lstm predict`: the CWT–LSTM regressor on sequence CSV files.
//
// Sequence CSV (docs/lstm.md): the format phm::lstm::read_sequence_csv reads
// (include/phm/lstm/sequence_csv.hpp).
#include "command.hpp"

#include <phm/features/standardizer.hpp>
#include <phm/io.hpp>
#include <phm/lstm.hpp>
#include <phm/pipeline.hpp>
#include <phm/prognostics.hpp>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace {

namespace lstm = phm::lstm;
using phm::Index;

using SequenceCsv = lstm::SequenceTable;  // the sequence CSV format, read by phm::lstm

struct TrainArgs {
  std::string in, config, out, history, init;
  std::size_t epochs = 60;
  Index batch = 32;
  double lr = 1e-3;
  std::uint64_t seed = phm::default_seed;
  std::uint64_t init_seed = phm::default_seed;
  bool no_shuffle = false;
  Index hidden = 32;
  Index layers = 1;
  std::size_t patience = 10;
  double validation_fraction = 0.15;
  double clip = 1.0;
  bool standardize = false;
  bool single = false;
  bool quiet = false;
};

// Initialise (or load), train and serialise a model in precision Scalar.
template <class Scalar>
nlohmann::json fit(const TrainArgs& a, const lstm::SequenceSet& train_set, const lstm::SequenceSet& val_set,
                   const lstm::TrainOptions& opt, lstm::TrainResult& result) {
  lstm::Model<Scalar> model;
  if (!a.init.empty()) {
    model = lstm::load<Scalar>(a.init);
    PHM_CHECK(model.config().input_size == train_set.feature_count(), "phm lstm train", "--init model expects ",
              model.config().input_size, " features but ", a.in, " has ", train_set.feature_count());
  } else {
    model = lstm::Model<Scalar>({.input_size = train_set.feature_count(), .hidden_size = a.hidden, .num_layers = a.layers},
                                a.init_seed);
  }
  result = lstm::train(model, train_set, val_set, opt);
  return lstm::to_json(model);
}

// Sequences straight from a pipeline configuration: §3–§5 and the CWT frames by phm::pipeline,
// then the configuration's sequence and split options; the split column marks train/validation/test.
SequenceCsv sequences_from_config(const std::string& path, const phm::cli::Progress& progress) {
  auto config = phm::io::read_json(path, [](const auto& doc) { return phm::pipeline::config_from_json(doc); });
  config.run_lstm = false;
  const auto res = phm::pipeline::run(config, [&](std::string_view stage, std::size_t done, std::size_t total) {
    progress(stage, done, total);
  });
  SequenceCsv out;
  out.has_target = out.has_group = true;
  for (Index j = 0; j < res.frequencies.size(); ++j) out.features.push_back("f" + std::to_string(j));
  for (std::size_t k = 0; k < res.modes.size(); ++k) {
    const auto& m = res.modes[k];
    out.set.append(lstm::make_sequences(m.frames, m.indicators[phm::pipeline::Results::primary].rul.head(m.frames.rows()), config.prognostics.sequences,
                                        static_cast<int>(k)));
  }
  const auto split = lstm::chronological_split(out.set, config.prognostics.split);
  out.splits.assign(static_cast<std::size_t>(out.set.size()), "train");
  for (const Index n : split.validation) out.splits[static_cast<std::size_t>(n)] = "validation";
  for (const Index n : split.test) out.splits[static_cast<std::size_t>(n)] = "test";
  for (Index n = 0; n < out.set.size(); ++n)
    out.ids.push_back(res.modes[static_cast<std::size_t>(out.set.group(n))].name + "_" + std::to_string(n));
  return out;
}

/// The train / validation / test sequences: from the data's split column when it has one, else a
/// chronological split with `validation_fraction` held out and no test part.
struct SplitIndices {
  std::vector<Index> train, validation, test;
};
SplitIndices split_indices(const SequenceCsv& data, double validation_fraction) {
  SplitIndices out;
  if (!data.splits.empty() && !data.splits.front().empty()) {
    for (Index n = 0; n < data.set.size(); ++n) {
      const auto& s = data.splits[static_cast<std::size_t>(n)];
      PHM_CHECK(s == "train" || s == "validation" || s == "test", "phm lstm train",
                "split must be train, validation or test, got \"", s, "\"");
      if (s == "train") out.train.push_back(n);
      if (s == "validation") out.validation.push_back(n);
      if (s == "test") out.test.push_back(n);
    }
  } else {
    const auto split = lstm::chronological_split(data.set, {.train_fraction = 1.0, .validation_fraction = validation_fraction});
    out.train = split.train;
    out.validation = split.validation;
  }
  return out;
}

/// --standardize: the scaler of every frame of the training sequences.
phm::features::Standardizer fit_frame_scaler(const lstm::SequenceSet& train_set) {
  Index rows = 0;
  for (Index n = 0; n < train_set.size(); ++n) rows += train_set.length(n);
  phm::Matrix all(rows, train_set.feature_count());
  Index r = 0;
  for (Index n = 0; n < train_set.size(); ++n) {
    all.middleRows(r, train_set.length(n)) = train_set.frames(n);
    r += train_set.length(n);
  }
  return phm::features::Standardizer::fit(all);
}

/// The set with every frame standardised (unchanged without a scaler).
lstm::SequenceSet rescaled(const lstm::SequenceSet& s, const std::optional<phm::features::Standardizer>& scaler) {
  if (!scaler) return s;
  lstm::SequenceSet o(s.feature_count());
  for (Index n = 0; n < s.size(); ++n) o.add(scaler->transform(s.frames(n)), s.target(n), s.group(n));
  return o;
}

/// --history: one row per epoch.
void write_history(const std::string& path, const lstm::TrainResult& result) {
  phm::io::Table h;
  phm::Vector epoch(static_cast<Index>(result.history.size())), tl(epoch.size()), vl(epoch.size()), gn(epoch.size());
  for (std::size_t k = 0; k < result.history.size(); ++k) {
    const auto i = static_cast<Index>(k);
    epoch[i] = static_cast<double>(result.history[k].epoch);
    tl[i] = result.history[k].train_loss;
    vl[i] = result.history[k].validation_loss;
    gn[i] = result.history[k].gradient_norm;
  }
  h.add_column("epoch", epoch);
  h.add_column("train_loss", tl);
  h.add_column("validation_loss", vl);
  h.add_column("gradient_norm", gn);
  phm::io::write_csv(path, h);
}

/// The summary lines on stderr.
void report_training(const SplitIndices& idx, const lstm::TrainResult& result, double test_rmse, double test_mae) {
  const char* reason = result.reason == lstm::StopReason::early_stopping ? "early stopping"
                       : result.reason == lstm::StopReason::max_epochs   ? "max epochs"
                                                                         : "non-finite gradient";
  std::fprintf(stderr, "[lstm train] %zu train / %zu validation sequences, %zu epochs (%s), best epoch %zu, "
               "best validation loss %.6g\n",
               idx.train.size(), idx.validation.size(), result.history.size(), reason, result.best_epoch,
               result.best_validation_loss);
  if (!idx.test.empty())
    std::fprintf(stderr, "[lstm train] %zu test sequences: RMSE %.4f, MAE %.4f\n", idx.test.size(), test_rmse, test_mae);
}

void run_train(const TrainArgs& a) {
  phm::cli::Progress progress(a.quiet);
  phm::cli::Stopwatch clock;
  PHM_CHECK(a.in.empty() != a.config.empty(), "phm lstm train", "give exactly one of --in and --config");
  const auto data = a.in.empty() ? sequences_from_config(a.config, progress) : lstm::read_sequence_csv(a.in, true);
  const std::string source = a.in.empty() ? a.config : a.in;
  const SplitIndices idx = split_indices(data, a.validation_fraction);
  PHM_CHECK(!idx.train.empty(), "phm lstm train", "no training sequences in ", source);
  std::optional<phm::features::Standardizer> scaler;
  if (a.standardize) scaler = fit_frame_scaler(data.set.subset(idx.train));
  const auto train_set = rescaled(data.set.subset(idx.train), scaler);
  const auto val_set = rescaled(data.set.subset(idx.validation), scaler);

  lstm::TrainOptions opt;
  opt.max_epochs = a.epochs;
  opt.batch_size = a.batch;
  opt.adam.learning_rate = a.lr;
  opt.seed = a.seed;
  opt.shuffle = !a.no_shuffle;
  opt.patience = a.patience;
  opt.clip_norm = a.clip;
  opt.on_epoch = [&](const lstm::EpochReport& r) { progress("lstm train", r.epoch, a.epochs); };
  lstm::TrainResult result;
  auto doc = a.single ? fit<float>(a, train_set, val_set, opt, result) : fit<double>(a, train_set, val_set, opt, result);
  double test_rmse = std::numeric_limits<double>::quiet_NaN(), test_mae = test_rmse;
  if (!idx.test.empty()) {
    const auto test_set = rescaled(data.set.subset(idx.test), scaler);
    const phm::Vector pred = lstm::model_from_json<double>(doc).predict(test_set);
    test_rmse = phm::prognostics::rmse(pred, test_set.targets());
    test_mae = phm::prognostics::mae(pred, test_set.targets());
  }
  if (!a.quiet && result.history.size() < a.epochs) progress("lstm train", a.epochs, a.epochs);

  if (scaler) doc["standardizer"] = scaler->to_json();
  doc["features"] = data.features;
  phm::io::write_json(a.out, doc);
  if (!a.history.empty()) write_history(a.history, result);
  if (!a.quiet) {
    report_training(idx, result, test_rmse, test_mae);
    progress.stage_done("lstm train", clock.seconds());
  }
}

void run_predict(const std::string& weights, const std::string& in, const std::string& out, bool quiet) {
  phm::cli::Stopwatch clock;
  const auto doc = phm::io::read_json(weights);
  const auto model = phm::io::in_json_file(weights, [&] { return lstm::model_from_json<double>(doc); });
  auto data = lstm::read_sequence_csv(in, false);
  if (doc.contains("features")) {  // by name first, so that the message names the column
    const auto names = phm::io::in_json_file(weights, [&] { return doc["features"].get<std::vector<std::string>>(); });
    for (std::size_t j = 0; j < names.size(); ++j)
      PHM_CHECK(j < data.features.size() && data.features[j] == names[j], "phm lstm predict", "the feature columns of ",
                in, " differ from those the model was trained on: feature ", j + 1, " is '", names[j], "' in ", weights,
                j < data.features.size() ? " but '" + data.features[j] + "' in " + in : " and missing in " + in);
  }
  PHM_CHECK(data.set.feature_count() == model.config().input_size, "phm lstm predict", in, " has ",
            data.set.feature_count(), " features but the model expects ", model.config().input_size);
  lstm::SequenceSet set = data.set;
  if (doc.contains("standardizer")) {
    const auto scaler =
        phm::io::in_json_file(weights, [&] { return phm::features::Standardizer::from_json(doc["standardizer"]); });
    set = lstm::SequenceSet(data.set.feature_count());
    for (Index n = 0; n < data.set.size(); ++n)
      set.add(scaler.transform(data.set.frames(n)), data.set.target(n), data.set.group(n));
  }
  const phm::Vector pred = model.predict(set);
  phm::io::Table t;
  t.add_column("sequence", data.ids);
  if (data.has_group) {
    phm::Vector g(set.size());
    for (Index n = 0; n < set.size(); ++n) g[n] = set.group(n);
    t.add_column("group", g);
  }
  if (data.has_target) t.add_column("target", set.targets());
  t.add_column("predicted", pred);
  phm::io::write_csv(out, t);
  if (!quiet) phm::cli::Progress(false).stage_done("lstm predict", clock.seconds());
}

void setup_lstm(CLI::App& app) {
  auto* cmd = app.add_subcommand("lstm", "Train an LSTM regressor on sequences, or predict with one (paper section 6).\n"
                                         "Sequence CSV: columns sequence, target, [group], [split], [step], features...");
  cmd->require_subcommand(1);

  auto args = std::make_shared<TrainArgs>();
  auto* tr = cmd->add_subcommand("train", "Train on a sequence CSV; write weights JSON (PyTorch state_dict names)");
  tr->add_option("--in", args->in, "sequence CSV")->check(CLI::ExistingFile);
  tr->add_option("--config", args->config,
                 "instead of --in: a pipeline configuration (phm.pipeline JSON, as phm reproduce); its sequence and "
                 "split options are used, the model/training options come from these flags")
      ->check(CLI::ExistingFile);
  tr->add_option("--out", args->out, "weights JSON to write")->required();
  tr->add_option("--history", args->history, "loss history CSV to write (epoch, train_loss, validation_loss, gradient_norm)");
  tr->add_option("--init", args->init, "start from these weights (JSON from phm or a PyTorch state_dict dump)")
      ->check(CLI::ExistingFile);
  tr->add_option("--epochs", args->epochs, "maximum epochs")->capture_default_str()->check(phm::cli::positive_number());
  tr->add_option("--batch", args->batch, "mini-batch size")->capture_default_str()->check(phm::cli::positive_number());
  tr->add_option("--lr", args->lr, "Adam learning rate")->capture_default_str()->check(phm::cli::positive_number());
  tr->add_option("--seed", args->seed, "shuffling seed")->capture_default_str();
  tr->add_option("--init-seed", args->init_seed, "initialisation seed (ignored with --init)")->capture_default_str();
  tr->add_flag("--no-shuffle", args->no_shuffle, "keep the file order in every epoch");
  tr->add_option("--hidden", args->hidden, "LSTM hidden units")->capture_default_str()->check(phm::cli::positive_number());
  tr->add_option("--layers", args->layers, "stacked LSTM layers")->capture_default_str()->check(phm::cli::positive_number());
  tr->add_option("--patience", args->patience, "early-stopping patience in epochs (0: never stop early)")
      ->capture_default_str();
  tr->add_option("--validation-fraction", args->validation_fraction,
                 "without a split column: last fraction of each group held out for validation (0: none)")
      ->capture_default_str()->check(CLI::Range(0.0, 1.0));
  tr->add_option("--clip", args->clip, "global gradient-norm clipping (0: off)")->capture_default_str();
  tr->add_flag("--standardize", args->standardize, "z-score features with the training frames' statistics (stored)");
  tr->add_flag("--float", args->single, "train in single precision (about 2x faster; weights saved as doubles)");
  tr->add_flag("-q,--quiet", args->quiet, "no progress on stderr");
  tr->callback([args] { run_train(*args); });

  auto weights = std::make_shared<std::string>();
  auto in = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto quiet = std::make_shared<bool>(false);
  auto* pr = cmd->add_subcommand("predict", "Predict every sequence of a CSV; write sequence,[group],[target],predicted");
  pr->add_option("--weights", *weights, "weights JSON")->required()->check(CLI::ExistingFile);
  pr->add_option("--in", *in, "sequence CSV (target optional)")->required()->check(CLI::ExistingFile);
  pr->add_option("--out", *out, "predictions CSV to write")->required();
  pr->add_flag("-q,--quiet", *quiet, "no timing on stderr");
  pr->callback([=] { run_predict(*weights, *in, *out, *quiet); });
}

}  // namespace

PHM_CLI_COMMAND(lstm, 60, setup_lstm)
