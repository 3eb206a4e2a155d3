// phm._core: the module definition, the exception translation and the JSON bridge.
#include "common.hpp"

#include <phm/core/version.hpp>

namespace phm::python {

nlohmann::json to_json(const py::handle& object) {
  const auto text = py::module_::import("json").attr("dumps")(object).cast<std::string>();
  return nlohmann::json::parse(text);
}

py::object from_json(const nlohmann::json& doc) { return py::module_::import("json").attr("loads")(doc.dump()); }

nlohmann::json json_argument(const py::handle& object, const char* what) {
  if (py::isinstance<py::str>(object)) {
    try {
      return nlohmann::json::parse(object.cast<std::string>());
    } catch (const nlohmann::json::exception& e) {
      throw phm::invalid_argument(std::string(what) + ": not a JSON text: " + e.what());
    }
  }
  if (!py::isinstance<py::dict>(object))
    throw phm::invalid_argument(std::string(what) + ": expected a dict or a JSON text, got " +
                                py::str(py::type::of(object).attr("__name__")).cast<std::string>());
  return to_json(object);
}

}  // namespace phm::python

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  using namespace phm::python;
  m.doc() = "phm compiled core (use the package phm, not this module)";
  m.attr("__version__") = phm::version_string();
  // phm::invalid_argument and phm::runtime_error derive from std::invalid_argument and
  // std::runtime_error, which pybind11 already turns into ValueError and RuntimeError with the
  // message. A malformed JSON document is bad input too.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const nlohmann::json::exception& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  struct Submodule {
    const char* name;
    const char* doc;
    void (*bind)(py::module_&);
  };
  for (const Submodule& sub : {Submodule{"dynamics", "§3: drivetrain simulation", bind_dynamics},
                               Submodule{"features", "§4: windows, features, standardisation, PCA, Mahalanobis", bind_features},
                               Submodule{"gmm", "§5 Eq. 2: Gaussian mixtures fitted by EM", bind_gmm},
                               Submodule{"health", "§5 Eq. 3-6: health indicators, references, Normalized-RUL", bind_health},
                               Submodule{"cwt", "§6: continuous wavelet transform", bind_cwt},
                               Submodule{"lstm", "§6: LSTM regressor", bind_lstm},
                               Submodule{"pipeline", "the paper end to end", bind_pipeline},
                               Submodule{"prognostics", "remaining useful life from run-to-failure fleets", bind_prognostics}}) {
    auto child = m.def_submodule(sub.name, sub.doc);
    sub.bind(child);
  }
}
