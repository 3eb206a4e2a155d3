// phm._core.lstm: the stacked LSTM + dense head (PyTorch nn.LSTM semantics), its state_dict with
// PyTorch names, sequence sets, and training (Adam, early stopping) with a Python callback per
// epoch that can stop the run. float64 (Model) and float32 (Model32, as PyTorch trains).
#include "common.hpp"

#include <phm/lstm.hpp>

namespace phm::python {
namespace {

using namespace phm::lstm;

Loss parse_loss(const std::string& name) {
  if (name == "mse") return Loss::mse;
  if (name == "mae") return Loss::mae;
  if (name == "huber") return Loss::huber;
  throw phm::invalid_argument("phm.lstm: loss must be \"mse\", \"mae\" or \"huber\", got \"" + name + "\"");
}

const char* reason_name(StopReason reason) {
  switch (reason) {
    case StopReason::early_stopping: return "early_stopping";
    case StopReason::non_finite_gradient: return "non_finite_gradient";
    case StopReason::callback: return "callback";
    case StopReason::max_epochs:
    default: return "max_epochs";
  }
}

py::dict epoch_dict(const EpochReport& r) {
  return py::dict(py::arg("epoch") = r.epoch, py::arg("train_loss") = r.train_loss,
                  py::arg("validation_loss") = r.validation_loss, py::arg("gradient_norm") = r.gradient_norm,
                  py::arg("improved") = r.improved);
}

/// Settings of one training run as given from Python.
struct TrainArguments {
  LoopOptions loop;
  AdamOptions adam;
  std::size_t patience = 10;
  double min_delta = 0;
  bool restore_best = true;
  std::optional<py::function> callback;
};

/// The reference trainer (Adam + early stopping), plus the user's callback: a truthy return stops
/// the run (StopReason::callback). The GIL is released for the loop and held for the callback only.
template <class Scalar, class L>
TrainResult train_with(Model<Scalar>& model, const SequenceSet& train_set, const SequenceSet& validation,
                       const TrainArguments& a, L loss) {
  const TrainingData<L> data{.train = train_set, .validation = validation, .loss = loss, .loop = a.loop};
  EarlyStopping early(a.patience, a.min_delta, a.restore_best);
  Adam<Scalar> adam(a.adam);
  const auto user = [&a](const EpochReport& report) -> bool {
    if (!a.callback) return false;
    py::gil_scoped_acquire gil;
    return py::bool_((*a.callback)(epoch_dict(report))).cast<bool>();
  };
  py::gil_scoped_release release;
  return train(model, data, adam, early, user);
}

template <class Scalar>
py::dict run_training(Model<Scalar>& model, const SequenceSet& train_set, const std::optional<SequenceSet>& validation,
                      const std::string& loss, const TrainArguments& a) {
  const SequenceSet& val = validation ? *validation : no_sequences();
  TrainResult r;
  switch (parse_loss(loss)) {
    case Loss::mae: r = train_with(model, train_set, val, a, MaeLoss{}); break;
    case Loss::huber: r = train_with(model, train_set, val, a, HuberLoss{}); break;
    case Loss::mse:
    default: r = train_with(model, train_set, val, a, MseLoss{}); break;
  }
  py::list history;
  for (const auto& e : r.history) history.append(epoch_dict(e));
  return py::dict(py::arg("history") = history, py::arg("best_epoch") = r.best_epoch,
                  py::arg("best_validation_loss") = r.best_validation_loss, py::arg("reason") = reason_name(r.reason));
}

template <class Scalar>
py::dict state_dict(const Model<Scalar>& model) {
  py::dict out;
  for (const auto& info : model.parameter_info()) {
    const auto tensor = model.parameter(info.name);
    if (info.cols == 1) {
      out[py::str(info.name)] = VectorX<Scalar>(tensor.col(0));
    } else {
      out[py::str(info.name)] = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>(tensor);
    }
  }
  return out;
}

template <class Scalar>
void load_state_dict(Model<Scalar>& model, const py::dict& state) {
  constexpr const char* where = "phm.lstm.Model.load_state_dict";
  for (const auto& item : state) {
    const auto key = py::str(item.first).cast<std::string>();
    bool known = false;
    for (const auto& info : model.parameter_info()) known = known || info.name == key;
    PHM_CHECK(known, where, "unexpected key \"", key, "\"");
  }
  for (const auto& info : model.parameter_info()) {
    PHM_CHECK(state.contains(info.name), where, "missing key \"", info.name, "\"");
    const auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(state[py::str(info.name)]);
    PHM_CHECK(array, where, "\"", info.name, "\" is not a numeric array");
    const bool vector_shape = info.cols == 1 && array.ndim() == 1 && array.shape(0) == info.rows;
    const bool matrix_shape = info.cols > 1 && array.ndim() == 2 && array.shape(0) == info.rows && array.shape(1) == info.cols;
    PHM_CHECK(vector_shape || matrix_shape, where, "\"", info.name, "\" must have shape (", info.rows,
              info.cols == 1 ? std::string(",)") : ", " + std::to_string(info.cols) + ")", ", got ndim ", array.ndim());
    const Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> values(
        array.data(), info.rows, info.cols);
    check_all_finite(values.reshaped(), where, info.name.c_str());
    model.parameter(info.name) = values.template cast<Scalar>();
  }
}

template <class Scalar>
void bind_model(py::module_& m, const char* name) {
  using M = Model<Scalar>;
  py::class_<M>(m, name, "stacked LSTM (torch.nn.LSTM, batch_first) + Linear(H, 1) head with an activation")
      .def(py::init([](Index input_size, Index hidden_size, Index num_layers, const std::string& activation,
                       std::uint64_t seed) {
             return M(ModelConfig{.input_size = input_size, .hidden_size = hidden_size, .num_layers = num_layers,
                                  .output_activation = activation_from_string(activation)},
                      seed);
           }),
           py::arg("input_size"), py::arg("hidden_size") = 32, py::arg("num_layers") = 1,
           py::arg("output_activation") = "sigmoid", py::arg("seed") = default_seed)
      .def_property_readonly("input_size", [](const M& x) { return x.config().input_size; })
      .def_property_readonly("hidden_size", [](const M& x) { return x.config().hidden_size; })
      .def_property_readonly("num_layers", [](const M& x) { return x.config().num_layers; })
      .def_property_readonly("output_activation",
                             [](const M& x) { return std::string(to_string(x.config().output_activation)); })
      .def_property_readonly("parameter_count", &M::parameter_count)
      .def_property_readonly("parameter_names", [](const M& x) {
        std::vector<std::string> names;
        for (const auto& info : x.parameter_info()) names.push_back(info.name);
        return names;
      })
      .def("state_dict", &state_dict<Scalar>, "{PyTorch name: array in torch shape} (a copy)")
      .def("load_state_dict", &load_state_dict<Scalar>, py::arg("state_dict"))
      .def("predict", &M::predict, py::arg("sequences"), py::arg("batch_size") = 256,
           py::call_guard<py::gil_scoped_release>())
      .def(
          "evaluate",
          [](const M& x, const SequenceSet& s, const std::string& loss, Index batch) {
            return x.evaluate(s, parse_loss(loss), batch);
          },
          py::arg("sequences"), py::arg("loss") = "mse", py::arg("batch_size") = 256)
      .def("to_json", [](const M& x) { return lstm::to_json(x).dump(); })
      .def_static(
          "from_json",
          [](const py::handle& doc, const std::string& activation) {
            return model_from_json<Scalar>(json_argument(doc, "doc"), activation_from_string(activation));
          },
          py::arg("doc"), py::arg("output_activation") = "sigmoid")
      .def(py::pickle([](const M& x) { return py::make_tuple(lstm::to_json(x).dump(), std::string(to_string(x.config().output_activation))); },
                      [](const py::tuple& t) {
                        return model_from_json<Scalar>(nlohmann::json::parse(t[0].cast<std::string>()),
                                                       activation_from_string(t[1].cast<std::string>()));
                      }));
  m.def(
      "train",
      [](M& model, const SequenceSet& train_set, const std::optional<SequenceSet>& validation, std::size_t max_epochs,
         Index batch_size, double learning_rate, double weight_decay, double clip_norm, const std::string& loss,
         bool shuffle, std::uint64_t seed, std::size_t patience, double min_delta, bool restore_best,
         std::optional<py::function> callback) {
        TrainArguments a;
        a.loop = {.max_epochs = max_epochs, .batch_size = batch_size, .clip_norm = clip_norm, .shuffle = shuffle, .seed = seed};
        a.adam.learning_rate = learning_rate;
        a.adam.weight_decay = weight_decay;
        a.patience = patience;
        a.min_delta = min_delta;
        a.restore_best = restore_best;
        a.callback = std::move(callback);
        return run_training(model, train_set, validation, loss, a);
      },
      "train in place (Adam, clip_grad_norm_, early stopping); callback(epoch: dict) -> truthy stops", py::arg("model"),
      py::arg("train"), py::arg("validation") = py::none(), py::arg("max_epochs") = 60, py::arg("batch_size") = 32,
      py::arg("learning_rate") = 1e-3, py::arg("weight_decay") = 0.0, py::arg("clip_norm") = 1.0,
      py::arg("loss") = "mse", py::arg("shuffle") = true, py::arg("seed") = default_seed, py::arg("patience") = 10,
      py::arg("min_delta") = 0.0, py::arg("restore_best") = true, py::arg("callback") = py::none());
}

SequenceSet from_array(const py::handle& object, const Eigen::Ref<const Vector>& targets,
                       const std::optional<std::vector<int>>& groups) {
  constexpr const char* where = "phm.lstm.SequenceSet.from_array";
  const auto X = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(object);
  PHM_CHECK(X && X.ndim() == 3, where, "X must be a numeric array of shape (N, T, F)");
  const Index n = X.shape(0), t = X.shape(1), f = X.shape(2);
  PHM_CHECK(targets.size() == n, where, "targets has ", targets.size(), " entries but X has ", n, " sequences");
  PHM_CHECK(!groups || static_cast<Index>(groups->size()) == n, where, "groups has ", groups ? groups->size() : 0,
            " entries but X has ", n, " sequences");
  SequenceSet set(f);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  for (Index i = 0; i < n; ++i)
    set.add(Eigen::Map<const RowMajor>(X.data() + i * t * f, t, f), targets[i],
            groups ? (*groups)[static_cast<std::size_t>(i)] : 0);
  return set;
}

void bind_sequences(py::module_& m) {
  py::class_<SequenceSet>(m, "SequenceSet", "N sequences of T_n frames x F features, one target (and group) each")
      .def(py::init<Index>(), py::arg("feature_count"))
      .def_static("from_array", &from_array, py::arg("X"), py::arg("targets"), py::arg("groups") = py::none())
      .def("add", &SequenceSet::add, py::arg("frames"), py::arg("target"), py::arg("group") = 0)
      .def("__len__", &SequenceSet::size)
      .def_property_readonly("feature_count", &SequenceSet::feature_count)
      .def_property_readonly("targets", &SequenceSet::targets)
      .def_property_readonly("groups", &SequenceSet::groups)
      .def("frames", [](const SequenceSet& s, Index n) { return Matrix(s.frames(n)); }, py::arg("n"))
      .def("length", &SequenceSet::length, py::arg("n"))
      .def("subset", &SequenceSet::subset, py::arg("indices"));
  m.def(
      "make_sequences",
      [](const Eigen::Ref<const Matrix>& frames, const Eigen::Ref<const Vector>& targets, Index length, Index stride,
         const std::string& target, int group) {
        PHM_CHECK(target == "median" || target == "last", "phm.lstm.make_sequences",
                  "target must be \"median\" or \"last\", got \"", target, "\"");
        return make_sequences(frames, targets,
                              {.length = length, .stride = stride,
                               .target = target == "median" ? SequenceTarget::median : SequenceTarget::last},
                              group);
      },
      py::arg("frames"), py::arg("window_targets"), py::arg("length") = 10, py::arg("stride") = 1,
      py::arg("target") = "median", py::arg("group") = 0);
  m.def(
      "chronological_split",
      [](const SequenceSet& s, double train_fraction, double validation_fraction) {
        const auto split = chronological_split(s, {.train_fraction = train_fraction,
                                                   .validation_fraction = validation_fraction});
        return py::make_tuple(split.train, split.validation, split.test);
      },
      py::arg("sequences"), py::arg("train_fraction") = 0.7, py::arg("validation_fraction") = 0.15);
}

}  // namespace

void bind_lstm(py::module_& m) {
  bind_sequences(m);
  bind_model<double>(m, "Model");
  bind_model<float>(m, "Model32");
}

}  // namespace phm::python
