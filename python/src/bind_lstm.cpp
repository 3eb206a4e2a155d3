#include "common.hpp"
namespace phm::python {
void bind_lstm(py::module_& m) { (void)m; }
}
