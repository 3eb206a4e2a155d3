#include "common.hpp"
namespace phm::python {
void bind_dynamics(py::module_& m) { (void)m; }
}
