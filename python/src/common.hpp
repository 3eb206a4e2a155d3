// Shared by every binding translation unit of phm._core (and its precompiled header):
// pybind11 with NumPy/Eigen conversion, and the few helpers every module needs.
//
// Conventions of the bindings (docs/python.md):
//  * arrays come in through Eigen::Ref<const ...>: a Fortran-ordered float64 array is used in place,
//    anything else (C order, float32, int, strided views) is converted once by pybind11;
//  * results are returned by value and moved into NumPy arrays (no copy);
//  * the GIL is released around every call that can take long (fits, transforms, simulations);
//  * phm::invalid_argument -> ValueError, phm::runtime_error -> RuntimeError (the library's message).
#ifndef PHM_PYTHON_COMMON_HPP
#define PHM_PYTHON_COMMON_HPP

#include <phm/core.hpp>

#include <nlohmann/json.hpp>
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <string>

namespace phm::python {

namespace py = pybind11;

/// A Python object (dict, list, str, numbers) as JSON, through Python's json module (so every
/// JSON-compatible value is accepted exactly as json.dumps would write it).
[[nodiscard]] nlohmann::json to_json(const py::handle& object);
/// A JSON document as Python objects (dicts, lists, floats, ints, str, None).
[[nodiscard]] py::object from_json(const nlohmann::json& doc);
/// A configuration given as a dict or as a JSON text.
[[nodiscard]] nlohmann::json json_argument(const py::handle& object, const char* what);

/// Pickling through the class's own JSON document (to_json().dump() / from_json): exact for doubles.
template <class T>
auto json_pickle() {
  return py::pickle([](const T& value) { return value.to_json().dump(); },
                    [](const std::string& text) { return T::from_json(nlohmann::json::parse(text)); });
}

void bind_dynamics(py::module_& m);
void bind_features(py::module_& m);
void bind_gmm(py::module_& m);
void bind_health(py::module_& m);
void bind_cwt(py::module_& m);
void bind_lstm(py::module_& m);
void bind_pipeline(py::module_& m);
void bind_prognostics(py::module_& m);

}  // namespace phm::python

#endif  // PHM_PYTHON_COMMON_HPP
