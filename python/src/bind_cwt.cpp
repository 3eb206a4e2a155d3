#include "common.hpp"
namespace phm::python {
void bind_cwt(py::module_& m) { (void)m; }
}
