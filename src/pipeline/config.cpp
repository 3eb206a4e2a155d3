// The "phm.pipeline" configuration document (docs/reproduce.md lists every key). Each section
// has one field table that drives both the reader and the writer.
#include <phm/io.hpp>
#include <phm/pipeline.hpp>

#include <array>
#include <concepts>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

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

// ---- Field tables: each key of each section listed ONCE (key, member, range), visited by the
// reader (FieldReader) and the writer (FieldWriter) below. Rules that tie keys together are in
// check_section(). The meaning of every key: docs/reproduce.md and the struct members.

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr std::int64_t no_limit = std::numeric_limits<std::int64_t>::max();

/// A JSON string naming one of a few values.
template <class T, std::size_t N> using Names = std::array<std::pair<const char*, T>, N>;
constexpr Names<cwt::Normalization, 2> normalization_names{{{"l1", cwt::Normalization::l1}, {"l2", cwt::Normalization::l2}}};
constexpr Names<cwt::Padding, 4> padding_names{{{"reflect", cwt::Padding::reflect},
                                                {"symmetric", cwt::Padding::symmetric},
                                                {"periodic", cwt::Padding::periodic},
                                                {"zero", cwt::Padding::zero}}};
constexpr Names<lstm::SequenceTarget, 2> target_names{{{"median", lstm::SequenceTarget::median}, {"last", lstm::SequenceTarget::last}}};
constexpr Names<bool, 2> precision_names{{{"float", true}, {"double", false}}};

/// Values kept as text in the file through their library's own spelling.
struct InitText {
  static std::string format(gmm::InitMethod m) { return std::string(gmm::to_string(m)); }
  static gmm::InitMethod parse(const std::string& s) { return gmm::parse_init_method(s); }
};
struct WaveletText {
  static std::string format(const cwt::Wavelet& w) { return w.name(); }
  static cwt::Wavelet parse(const std::string& s) { return cwt::Wavelet::parse(s); }
};
struct CovarianceText {
  static std::string format(gmm::CovarianceType t) { return std::string(gmm::to_string(t)); }
  static gmm::CovarianceType parse(const std::string& s) { return gmm::parse_covariance_type(s); }
};

template <class S, class T> concept SectionOf = std::same_as<std::remove_const_t<S>, T>;

/// "input": a recorded signal instead of the simulator.
template <SectionOf<SignalInput> S, class V> void fields(S& in, V& v) {
  v.text("csv", in.csv);
  v.text("column", in.column);
  v.text("label_column", in.label_column);
  v.texts("healthy_labels", in.healthy_labels);
  v.number("sample_rate", in.sample_rate, 0.0, inf, true);
  v.number("skip_seconds", in.skip_seconds, 0.0, inf);
}

/// "features" (§4).
template <SectionOf<FeatureStage> S, class V> void fields(S& f, V& v) {
  v.integer("window", f.windows.length, 2, no_limit);
  v.integer("hop", f.windows.hop, 1, no_limit);
  v.integer("offset", f.windows.offset, 0, no_limit);
  v.boolean("extended", f.extended);
  v.number("mahalanobis_level", f.mahalanobis_level, 0.5, 0.999999);
  v.number("holdout_fraction", f.holdout_fraction, 0.05, 0.9);
}

/// "gmm" (§5, Eq. 2): the model selection and its EM settings.
template <SectionOf<gmm::SelectOptions> S, class V> void fields(S& g, V& v) {
  v.integer("k_min", g.k_min, 1, 64);
  v.integer("k_max", g.k_max, 1, 64);
  v.template text_list<CovarianceText>("covariance_types", g.covariance_types);
  v.integer("restarts", g.fit.n_init, 1, 1000);
  v.number("reg_covar", g.fit.reg_covar, 0.0, inf);
  v.number("tol", g.fit.tol, -inf, inf, true);
  v.integer("max_iter", g.fit.max_iter, 1, 100000);
  v.template text_as<InitText>("init", g.fit.init);
  v.seed("seed", g.fit.seed);
}

/// "health" (Eq. 6).
template <SectionOf<HealthStage> S, class V> void fields(S& h, V& v) { v.number("k_sigma", h.k_sigma, -inf, inf, true); }

/// "cwt" (§6): the scale grid and the transform.
template <SectionOf<PrognosticsStage> S, class V> void cwt_fields(S& p, V& v) {
  v.number("fmin", p.fmin, -inf, inf, true);
  v.number("fmax", p.fmax, -inf, inf, true);
  v.number("voices", p.voices, -inf, inf, true);
  v.template text_as<WaveletText>("wavelet", p.cwt.wavelet);
  v.choice("normalization", p.cwt.normalization, normalization_names);
  v.choice("padding", p.cwt.padding, padding_names);
  v.boolean("multirate", p.multirate);
}

/// "lstm" (§6, Fig. 8): sequences, model, training, split and precision.
template <SectionOf<Config> S, class V> void lstm_fields(S& c, V& v) {
  auto& p = c.prognostics;
  v.boolean("enabled", c.run_lstm);
  v.integer("sequence_length", p.sequences.length, 1, 100000);
  v.integer("stride", p.sequences.stride, 1, 100000);
  v.choice("target", p.sequences.target, target_names);
  v.integer("hidden", p.model.hidden_size, 1, 4096);
  v.integer("layers", p.model.num_layers, 1, 16);
  v.number("learning_rate", p.train.adam.learning_rate, -inf, inf, true);
  v.integer("batch", p.train.batch_size, 1, 1 << 20);
  v.integer("max_epochs", p.train.max_epochs, 1, 100000);
  v.integer("patience", p.train.patience, 0, 100000);
  v.number("clip_norm", p.train.clip_norm, 0.0, inf);
  v.boolean("shuffle", p.train.shuffle);
  v.seed("seed", p.train.seed);
  v.seed("model_seed", p.model_seed);
  v.number("train_fraction", p.split.train_fraction, 0.05, 0.95);
  v.number("validation_fraction", p.split.validation_fraction, 0.0, 0.9);
  v.choice("precision", p.single_precision, precision_names);
}

template <class T, std::size_t N> const char* name_of(T value, const Names<T, N>& names) {
  for (const auto& [name, v] : names)
    if (v == value) return name;
  return names.front().first;
}

/// JSON → value: an absent key keeps the current value, a present one is checked by JsonReader.
struct FieldReader {
  io::JsonReader& r;
  void number(const char* key, double& x, double lo, double hi, bool positive = false) {
    x = positive ? r.positive(key, x) : r.number(key, x, lo, hi);
  }
  template <class T> void integer(const char* key, T& x, std::int64_t lo, std::int64_t hi) {
    x = static_cast<T>(r.integer(key, static_cast<std::int64_t>(x), lo, hi));
  }
  void seed(const char* key, std::uint64_t& x) { x = r.seed(key, x); }
  void boolean(const char* key, bool& x) { x = r.boolean(key, x); }
  void text(const char* key, std::string& x) { x = r.text(key, x); }
  void texts(const char* key, std::vector<std::string>& x) { x = r.texts(key, x); }
  template <class T, std::size_t N> void choice(const char* key, T& x, const Names<T, N>& names) {
    std::vector<std::string> choices;
    for (const auto& n : names) choices.emplace_back(n.first);
    const std::string s = r.choice(key, name_of(x, names), choices);
    for (const auto& [name, v] : names)
      if (s == name) x = v;
  }
  template <class Text, class T> void text_as(const char* key, T& x) {
    if (r.find(key)) x = Text::parse(r.text(key, ""));
  }
  template <class Text, class T> void text_list(const char* key, std::vector<T>& x) {
    if (!r.find(key)) return;
    const std::vector<std::string> names = r.texts(key, {});
    PHM_CHECK(!names.empty(), r.at(key), "must name at least one type");
    x.clear();
    for (const auto& n : names) x.push_back(Text::parse(n));
  }
};

/// value → JSON: every key.
struct FieldWriter {
  json& j;
  void number(const char* key, double x, double, double, bool = false) { j[key] = x; }
  template <class T> void integer(const char* key, T x, std::int64_t, std::int64_t) { j[key] = x; }
  void seed(const char* key, std::uint64_t x) { j[key] = x; }
  void boolean(const char* key, bool x) { j[key] = x; }
  void text(const char* key, const std::string& x) { j[key] = x; }
  void texts(const char* key, const std::vector<std::string>& x) { j[key] = x; }
  template <class T, std::size_t N> void choice(const char* key, T x, const Names<T, N>& names) { j[key] = name_of(x, names); }
  template <class Text, class T> void text_as(const char* key, const T& x) { j[key] = Text::format(x); }
  template <class Text, class T> void text_list(const char* key, const std::vector<T>& x) {
    std::vector<std::string> names;
    for (const auto& e : x) names.push_back(Text::format(e));
    j[key] = names;
  }
};

/// The rules that tie keys of one section together.
void check_section(const SignalInput& in) {
  PHM_CHECK(!in.csv.empty(), "input.csv", "the path of the signal CSV is required");
  PHM_CHECK(!in.healthy_labels.empty(), "input.healthy_labels", "at least one healthy label is required");
}
void check_section(const gmm::SelectOptions& g) {
  PHM_CHECK(g.k_max >= g.k_min, "gmm.k_max", "must be >= k_min (", g.k_min, "), got ", g.k_max);
}
void check_section(const PrognosticsStage& p) { PHM_CHECK(p.fmax > p.fmin, "cwt.fmax", "must exceed fmin (", p.fmin, "), got ", p.fmax); }
void check_section(const FeatureStage&) {}
void check_section(const HealthStage&) {}
void check_section(const Config&) {}

/// The `visit` of a section: its field table.
struct Fields {
  template <class T, class V> void operator()(T& s, V& v) const { fields(s, v); }
};
struct CwtFields {
  template <class T, class V> void operator()(T& s, V& v) const { cwt_fields(s, v); }
};
struct LstmFields {
  template <class T, class V> void operator()(T& s, V& v) const { lstm_fields(s, v); }
};

template <class Table, class T> void read_section(const json& j, const char* key, T& section, Table table = {}) {
  io::JsonReader r(j, key);
  FieldReader reader{r};
  table(section, reader);
  r.finish();
  check_section(section);
}

template <class Table, class T> json write_section(const T& section, Table table = {}) {
  json j = json::object();
  FieldWriter writer{j};
  table(section, writer);
  return j;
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
  if (const json* v = r.find("input"); v && !v->is_null()) read_section<Fields>(*v, "input", c.input.emplace());
  if (const json* v = r.find("features")) read_section<Fields>(*v, "features", c.features);
  if (const json* v = r.find("gmm")) read_section<Fields>(*v, "gmm", c.health.gmm);
  if (const json* v = r.find("health")) read_section<Fields>(*v, "health", c.health);
  if (const json* v = r.find("cwt")) read_section<CwtFields>(*v, "cwt", c.prognostics);
  if (const json* v = r.find("lstm")) read_section<LstmFields>(*v, "lstm", c);
  c.threads = static_cast<unsigned>(r.integer("threads", c.threads, 0, 1024));
  r.finish();
  return c;
}

json config_to_json(const Config& c) {
  json doc = dynamics::config_to_json(c.simulation);
  doc["format"] = "phm.pipeline";
  doc["version"] = 1;
  if (c.input) doc["input"] = write_section<Fields>(*c.input);
  doc["features"] = write_section<Fields>(c.features);
  doc["gmm"] = write_section<Fields>(c.health.gmm);
  doc["health"] = write_section<Fields>(c.health);
  doc["cwt"] = write_section<CwtFields>(c.prognostics);
  doc["lstm"] = write_section<LstmFields>(c);
  doc["threads"] = c.threads;
  return doc;
}

}  // namespace phm::pipeline
