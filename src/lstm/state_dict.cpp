// phm::lstm state_dict JSON import/export.
#include <phm/io.hpp>
#include <phm/lstm/state_dict.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace phm::lstm {

namespace {

constexpr const char* kFormat = "phm.lstm";
constexpr int kVersion = 1;

nlohmann::json tensor_json(const Eigen::Ref<const Matrix>& m, bool vector) {
  if (vector) return std::vector<double>(m.data(), m.data() + m.size());
  nlohmann::json rows = nlohmann::json::array();
  for (Index r = 0; r < m.rows(); ++r) {
    std::vector<double> row(static_cast<std::size_t>(m.cols()));
    for (Index c = 0; c < m.cols(); ++c) row[static_cast<std::size_t>(c)] = m(r, c);
    rows.push_back(std::move(row));
  }
  return rows;
}

// Shape of a JSON tensor: {n} for a list of numbers, {rows, cols} for a list of equal-length lists.
std::vector<Index> shape_of(const nlohmann::json& t, const std::string& name, const char* where) {
  PHM_CHECK(t.is_array() && !t.empty(), where, "tensor \"", name, "\" must be a non-empty array");
  if (!t.front().is_array()) return {static_cast<Index>(t.size())};
  const auto cols = t.front().size();
  for (const auto& row : t)
    PHM_CHECK(row.is_array() && row.size() == cols, where, "tensor \"", name, "\" has rows of different lengths");
  return {static_cast<Index>(t.size()), static_cast<Index>(cols)};
}

const nlohmann::json* lookup(const nlohmann::json& sd, const std::string& name) {
  if (sd.contains(name)) return &sd.at(name);
  const std::string prefix = "lstm.";
  if (name.rfind(prefix, 0) == 0 && sd.contains(name.substr(prefix.size()))) return &sd.at(name.substr(prefix.size()));
  return nullptr;
}

const nlohmann::json& require(const nlohmann::json& sd, const std::string& name, const char* where) {
  const auto* t = lookup(sd, name);
  PHM_CHECK(t != nullptr, where, "state_dict has no tensor \"", name, "\"");
  return *t;
}

}  // namespace

const char* to_string(Activation activation) noexcept {
  return activation == Activation::sigmoid ? "sigmoid" : "identity";
}

Activation activation_from_string(std::string_view name) {
  if (name == "sigmoid") return Activation::sigmoid;
  if (name == "identity") return Activation::identity;
  ::phm::detail::raise<invalid_argument>("phm::lstm::activation_from_string: unknown activation \"", name,
                                         "\" (expected \"sigmoid\" or \"identity\")");
}

template <class Scalar>
nlohmann::json to_json(const Model<Scalar>& model) {
  const auto& cfg = model.config();
  nlohmann::json sd = nlohmann::json::object();
  for (const auto& p : model.parameter_info()) {
    const Matrix m = model.parameter(p.name).template cast<double>();
    sd[p.name] = tensor_json(m, p.cols == 1 && p.name.find("bias") != std::string::npos);
  }
  return {{"format", kFormat},
          {"version", kVersion},
          {"config",
           {{"input_size", cfg.input_size},
            {"hidden_size", cfg.hidden_size},
            {"num_layers", cfg.num_layers},
            {"output_activation", to_string(cfg.output_activation)}}},
          {"state_dict", std::move(sd)}};
}

namespace {

/// The model is never larger than the file that describes it: count the numbers of the tensors
/// before the parameters are allocated (a 200-byte file may claim 10^7 layers).
void check_parameter_budget(const nlohmann::json& sd, const ModelConfig& cfg, const char* where) {
  double numbers = 0;
  for (const auto& t : sd.items())
    if (t.value().is_array() && !t.value().empty())
      numbers += static_cast<double>(t.value().size()) *
                 (t.value().front().is_array() ? static_cast<double>(t.value().front().size()) : 1.0);
  const double h = static_cast<double>(cfg.hidden_size), f = static_cast<double>(cfg.input_size);
  const double needed = 4 * h * (f + h + 2) + (static_cast<double>(cfg.num_layers) - 1) * 4 * h * (2 * h + 2) + h + 1;
  // The slack leaves a few missing numbers to the tensor-by-tensor checks of model_from_json, which name the
  // tensor; the allocation stays bounded by the size of the file.
  PHM_CHECK(cfg.hidden_size >= 1 && cfg.input_size >= 1 && cfg.num_layers >= 1 && needed <= 2 * numbers + 4096, where,
            "config (input_size ", cfg.input_size, ", hidden_size ", cfg.hidden_size, ", num_layers ", cfg.num_layers,
            ") needs ", needed, " parameters but the tensors hold ", numbers, " numbers");
}

}  // namespace

template <class Scalar>
Model<Scalar> model_from_json(const nlohmann::json& doc, Activation activation) {
  constexpr const char* where = "phm::lstm::model_from_json";
  PHM_CHECK(doc.is_object(), where, "expected a JSON object");
  ModelConfig cfg;
  const nlohmann::json* sd = &doc;
  if (doc.contains("format")) {
    io::check_format(doc, kFormat, kVersion, where);
    PHM_CHECK(doc.contains("config") && doc["config"].is_object(), where, "missing object \"config\"");
    PHM_CHECK(doc.contains("state_dict") && doc["state_dict"].is_object(), where, "missing object \"state_dict\"");
    const auto& c = doc["config"];
    try {
      cfg.input_size = c.at("input_size").get<Index>();
      cfg.hidden_size = c.at("hidden_size").get<Index>();
      cfg.num_layers = c.at("num_layers").get<Index>();
      cfg.output_activation = activation_from_string(c.at("output_activation").get<std::string>());
    } catch (const nlohmann::json::exception& e) {
      ::phm::detail::raise<invalid_argument>(where, ": bad \"config\": ", e.what());
    }
    sd = &doc["state_dict"];
    // Before the model is allocated: every layer has 4 tensors in the file, and the first one
    // has the declared shape, so the model is never larger than the file that describes it.
    PHM_CHECK(cfg.num_layers >= 1 && cfg.hidden_size >= 1 && cfg.input_size >= 1, where,
              "config sizes must be >= 1, got input_size ", cfg.input_size, ", hidden_size ", cfg.hidden_size,
              ", num_layers ", cfg.num_layers);
    PHM_CHECK(static_cast<double>(cfg.num_layers) * 4 <= static_cast<double>(sd->size()), where, "config.num_layers = ",
              cfg.num_layers, " needs ", 4.0 * static_cast<double>(cfg.num_layers), " tensors but \"state_dict\" has ",
              sd->size());
    const auto s0 = shape_of(require(*sd, "lstm.weight_ih_l0", where), "lstm.weight_ih_l0", where);
    PHM_CHECK(s0.size() == 2 && static_cast<double>(s0[0]) == 4.0 * static_cast<double>(cfg.hidden_size) &&
                  s0[1] == cfg.input_size,
              where, "tensor \"lstm.weight_ih_l0\" does not have the shape (4 * hidden_size, input_size) = (",
              4.0 * static_cast<double>(cfg.hidden_size), ", ", cfg.input_size, ") of \"config\"");
  } else {
    // Bare state_dict: infer the architecture from the shapes.
    const auto s_ih = shape_of(require(doc, "lstm.weight_ih_l0", where), "lstm.weight_ih_l0", where);
    PHM_CHECK(s_ih.size() == 2 && s_ih[0] % 4 == 0, where, "lstm.weight_ih_l0 must be a (4H, F) matrix");
    cfg.hidden_size = s_ih[0] / 4;
    cfg.input_size = s_ih[1];
    cfg.num_layers = 0;
    while (lookup(doc, "lstm.weight_ih_l" + std::to_string(cfg.num_layers)) != nullptr) ++cfg.num_layers;
    cfg.output_activation = activation;
  }
  check_parameter_budget(*sd, cfg, where);
  Model<Scalar> model(cfg, 0);
  for (const auto& p : model.parameter_info()) {
    const auto& t = require(*sd, p.name, where);
    const auto shape = shape_of(t, p.name, where);
    const bool vector = p.cols == 1 && p.name.find("bias") != std::string::npos;
    const bool ok = vector ? (shape.size() == 1 && shape[0] == p.rows)
                           : (shape.size() == 2 && shape[0] == p.rows && shape[1] == p.cols);
    PHM_CHECK(ok, where, "tensor \"", p.name, "\" has shape (", shape[0], shape.size() == 2 ? ", " : "",
              shape.size() == 2 ? std::to_string(shape[1]) : std::string(), ") but (", p.rows,
              vector ? "" : ", ", vector ? std::string() : std::to_string(p.cols), ") is expected");
    auto m = model.parameter(p.name);
    for (Index r = 0; r < p.rows; ++r) {
      for (Index c = 0; c < p.cols; ++c) {
        const auto& v = vector ? t[static_cast<std::size_t>(r)] : t[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
        PHM_CHECK(v.is_number(), where, "tensor \"", p.name, "\" has a non-numeric entry at (", r, ", ", c, ")");
        const double x = v.template get<double>();
        PHM_CHECK(std::isfinite(x), where, "tensor \"", p.name, "\" has a non-finite entry at (", r, ", ", c, ")");
        m(r, c) = static_cast<Scalar>(x);
      }
    }
  }
  return model;
}

template <class Scalar>
void save(const Model<Scalar>& model, const std::filesystem::path& path) {
  io::write_json(path, to_json(model));
}

template <class Scalar>
Model<Scalar> load(const std::filesystem::path& path, Activation activation) {
  return io::read_json(path, [&](const nlohmann::json& doc) { return phm::lstm::model_from_json<Scalar>(doc, activation); });
}

template nlohmann::json to_json<double>(const Model<double>&);
template nlohmann::json to_json<float>(const Model<float>&);
template Model<double> model_from_json<double>(const nlohmann::json&, Activation);
template Model<float> model_from_json<float>(const nlohmann::json&, Activation);
template void save<double>(const Model<double>&, const std::filesystem::path&);
template void save<float>(const Model<float>&, const std::filesystem::path&);
template Model<double> load<double>(const std::filesystem::path&, Activation);
template Model<float> load<float>(const std::filesystem::path&, Activation);

}  // namespace phm::lstm
