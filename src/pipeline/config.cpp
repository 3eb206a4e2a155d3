// The "phm.pipeline" configuration document (docs/reproduce.md lists every key).
#include <phm/io.hpp>
#include <phm/pipeline.hpp>

namespace phm::pipeline {

using nlohmann::json;

gmm::SelectOptions HealthStage::default_gmm() {
  gmm::SelectOptions s;
  s.k_min = 1;
  s.k_max = 8;
  s.covariance_types = {gmm::CovarianceType::full};
  s.fit.n_init = 5;
  s.fit.reg_covar = 1e-6;
  s.fit.seed = default_seed;
  return s;
}

lstm::ModelConfig PrognosticsStage::default_model() {
  lstm::ModelConfig m;
  m.hidden_size = 32;
  m.num_layers = 1;
  m.output_activation = lstm::Activation::sigmoid;
  return m;
}

Config paper_config() { return Config{}; }

namespace {

const char* padding_name(cwt::Padding p) {
  switch (p) {
    case cwt::Padding::reflect: return "reflect";
    case cwt::Padding::symmetric: return "symmetric";
    case cwt::Padding::periodic: return "periodic";
    case cwt::Padding::zero: return "zero";
  }
  return "reflect";
}

cwt::Padding parse_padding(const std::string& s) {
  if (s == "symmetric") return cwt::Padding::symmetric;
  if (s == "periodic") return cwt::Padding::periodic;
  if (s == "zero") return cwt::Padding::zero;
  return cwt::Padding::reflect;
}

void read_input(const json& j, Config& c) {
  io::JsonReader r(j, "input");
  SignalInput in;
  in.csv = r.text("csv", "");
  PHM_CHECK(!in.csv.empty(), "input.csv", "the path of the signal CSV is required");
  in.column = r.text("column", in.column);
  in.label_column = r.text("label_column", in.label_column);
  in.healthy_labels = r.texts("healthy_labels", {});
  PHM_CHECK(!in.healthy_labels.empty(), "input.healthy_labels", "at least one healthy label is required");
  in.sample_rate = r.positive("sample_rate", in.sample_rate);
  in.skip_seconds = r.number("skip_seconds", in.skip_seconds, 0.0);
  r.finish();
  c.input = std::move(in);
}

void read_features(const json& j, FeatureStage& f) {
  io::JsonReader r(j, "features");
  f.windows.length = r.integer("window", f.windows.length, 2);
  f.windows.hop = r.integer("hop", f.windows.hop, 1);
  f.windows.offset = r.integer("offset", f.windows.offset, 0);
  f.extended = r.boolean("extended", f.extended);
  f.mahalanobis_level = r.number("mahalanobis_level", f.mahalanobis_level, 0.5, 0.999999);
  f.holdout_fraction = r.number("holdout_fraction", f.holdout_fraction, 0.05, 0.9);
  r.finish();
}

void read_gmm(const json& j, gmm::SelectOptions& g) {
  io::JsonReader r(j, "gmm");
  g.k_min = r.integer("k_min", g.k_min, 1, 64);
  g.k_max = r.integer("k_max", g.k_max, 1, 64);
  PHM_CHECK(g.k_max >= g.k_min, "gmm.k_max", "must be >= k_min (", g.k_min, "), got ", g.k_max);
  std::vector<std::string> types;
  for (const auto t : g.covariance_types) types.emplace_back(gmm::to_string(t));
  types = r.texts("covariance_types", types);
  PHM_CHECK(!types.empty(), "gmm.covariance_types", "must name at least one type");
  g.covariance_types.clear();
  for (const auto& t : types) g.covariance_types.push_back(gmm::parse_covariance_type(t));
  g.fit.n_init = r.integer("restarts", g.fit.n_init, 1, 1000);
  g.fit.reg_covar = r.number("reg_covar", g.fit.reg_covar, 0.0);
  g.fit.tol = r.positive("tol", g.fit.tol);
  g.fit.max_iter = r.integer("max_iter", g.fit.max_iter, 1, 100000);
  g.fit.init = gmm::parse_init_method(r.text("init", std::string(gmm::to_string(g.fit.init))));
  g.fit.seed = r.seed("seed", g.fit.seed);
  r.finish();
}

void read_cwt(const json& j, PrognosticsStage& p) {
  io::JsonReader r(j, "cwt");
  p.fmin = r.positive("fmin", p.fmin);
  p.fmax = r.positive("fmax", p.fmax);
  PHM_CHECK(p.fmax > p.fmin, "cwt.fmax", "must exceed fmin (", p.fmin, "), got ", p.fmax);
  p.voices = r.positive("voices", p.voices);
  p.cwt.wavelet = cwt::Wavelet::parse(r.text("wavelet", p.cwt.wavelet.name()));
  p.cwt.normalization = r.choice("normalization", p.cwt.normalization == cwt::Normalization::l1 ? "l1" : "l2",
                                 {"l1", "l2"}) == "l1"
                            ? cwt::Normalization::l1
                            : cwt::Normalization::l2;
  p.cwt.padding = parse_padding(
      r.choice("padding", padding_name(p.cwt.padding), {"reflect", "symmetric", "periodic", "zero"}));
  p.multirate = r.boolean("multirate", p.multirate);
  r.finish();
}

void read_lstm(const json& j, Config& c) {
  io::JsonReader r(j, "lstm");
  auto& p = c.prognostics;
  c.run_lstm = r.boolean("enabled", c.run_lstm);
  p.sequences.length = r.integer("sequence_length", p.sequences.length, 1, 100000);
  p.sequences.stride = r.integer("stride", p.sequences.stride, 1, 100000);
  p.sequences.target = r.choice("target", p.sequences.target == lstm::SequenceTarget::median ? "median" : "last",
                                {"median", "last"}) == "median"
                           ? lstm::SequenceTarget::median
                           : lstm::SequenceTarget::last;
  p.model.hidden_size = r.integer("hidden", p.model.hidden_size, 1, 4096);
  p.model.num_layers = r.integer("layers", p.model.num_layers, 1, 16);
  p.train.adam.learning_rate = r.positive("learning_rate", p.train.adam.learning_rate);
  p.train.batch_size = r.integer("batch", p.train.batch_size, 1, 1 << 20);
  p.train.max_epochs = static_cast<std::size_t>(r.integer("max_epochs", static_cast<std::int64_t>(p.train.max_epochs), 1, 100000));
  p.train.patience = static_cast<std::size_t>(r.integer("patience", static_cast<std::int64_t>(p.train.patience), 0, 100000));
  p.train.clip_norm = r.number("clip_norm", p.train.clip_norm, 0.0);
  p.train.shuffle = r.boolean("shuffle", p.train.shuffle);
  p.train.seed = r.seed("seed", p.train.seed);
  p.model_seed = r.seed("model_seed", p.model_seed);
  p.split.train_fraction = r.number("train_fraction", p.split.train_fraction, 0.05, 0.95);
  p.split.validation_fraction = r.number("validation_fraction", p.split.validation_fraction, 0.0, 0.9);
  p.single_precision = r.choice("precision", p.single_precision ? "float" : "double", {"float", "double"}) == "float";
  r.finish();
}

}  // namespace

Config config_from_json(const json& doc) {
  io::check_format(doc, "phm.pipeline", 1, "pipeline configuration");
  Config c;
  io::JsonReader r(doc, "");
  r.find("format");
  r.find("version");
  r.text("description", "");
  // The dynamics module reads its own three keys (and rejects unknown keys inside them).
  json sim = json::object();
  for (const char* key : {"drivetrain", "modes", "scenario"})
    if (const json* v = r.find(key)) sim[key] = *v;
  c.simulation = dynamics::config_from_json(sim);
  if (const json* v = r.find("input"); v && !v->is_null()) read_input(*v, c);
  if (const json* v = r.find("features")) read_features(*v, c.features);
  if (const json* v = r.find("gmm")) read_gmm(*v, c.health.gmm);
  if (const json* v = r.find("health")) {
    io::JsonReader h(*v, "health");
    c.health.k_sigma = h.positive("k_sigma", c.health.k_sigma);
    h.finish();
  }
  if (const json* v = r.find("cwt")) read_cwt(*v, c.prognostics);
  if (const json* v = r.find("lstm")) read_lstm(*v, c);
  c.threads = static_cast<unsigned>(r.integer("threads", c.threads, 0, 1024));
  r.finish();
  return c;
}

json config_to_json(const Config& c) {
  json doc = dynamics::config_to_json(c.simulation);
  doc["format"] = "phm.pipeline";
  doc["version"] = 1;
  if (c.input) {
    const auto& in = *c.input;
    doc["input"] = {{"csv", in.csv},
                    {"column", in.column},
                    {"label_column", in.label_column},
                    {"healthy_labels", in.healthy_labels},
                    {"sample_rate", in.sample_rate},
                    {"skip_seconds", in.skip_seconds}};
  }
  const auto& f = c.features;
  doc["features"] = {{"window", f.windows.length},          {"hop", f.windows.hop},
                     {"offset", f.windows.offset},          {"extended", f.extended},
                     {"mahalanobis_level", f.mahalanobis_level}, {"holdout_fraction", f.holdout_fraction}};
  const auto& g = c.health.gmm;
  std::vector<std::string> types;
  for (const auto t : g.covariance_types) types.emplace_back(gmm::to_string(t));
  doc["gmm"] = {{"k_min", g.k_min},         {"k_max", g.k_max},         {"covariance_types", types},
                {"restarts", g.fit.n_init}, {"reg_covar", g.fit.reg_covar}, {"tol", g.fit.tol},
                {"max_iter", g.fit.max_iter}, {"init", std::string(gmm::to_string(g.fit.init))}, {"seed", g.fit.seed}};
  doc["health"] = {{"k_sigma", c.health.k_sigma}};
  const auto& p = c.prognostics;
  doc["cwt"] = {{"fmin", p.fmin},
                {"fmax", p.fmax},
                {"voices", p.voices},
                {"wavelet", p.cwt.wavelet.name()},
                {"normalization", p.cwt.normalization == cwt::Normalization::l1 ? "l1" : "l2"},
                {"padding", padding_name(p.cwt.padding)},
                {"multirate", p.multirate}};
  doc["lstm"] = {{"enabled", c.run_lstm},
                 {"sequence_length", p.sequences.length},
                 {"stride", p.sequences.stride},
                 {"target", p.sequences.target == lstm::SequenceTarget::median ? "median" : "last"},
                 {"hidden", p.model.hidden_size},
                 {"layers", p.model.num_layers},
                 {"learning_rate", p.train.adam.learning_rate},
                 {"batch", p.train.batch_size},
                 {"max_epochs", p.train.max_epochs},
                 {"patience", p.train.patience},
                 {"clip_norm", p.train.clip_norm},
                 {"shuffle", p.train.shuffle},
                 {"seed", p.train.seed},
                 {"model_seed", p.model_seed},
                 {"train_fraction", p.split.train_fraction},
                 {"validation_fraction", p.split.validation_fraction},
                 {"precision", p.single_precision ? "float" : "double"}};
  doc["threads"] = c.threads;
  return doc;
}

}  // namespace phm::pipeline
