#include "common.hpp"
namespace phm::python {
void bind_pipeline(py::module_& m) { (void)m; }
}
