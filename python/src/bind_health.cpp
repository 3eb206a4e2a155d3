#include "common.hpp"
namespace phm::python {
void bind_health(py::module_& m) { (void)m; }
}
