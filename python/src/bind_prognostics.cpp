#include "common.hpp"
namespace phm::python {
void bind_prognostics(py::module_& m) { (void)m; }
}
