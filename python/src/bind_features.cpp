#include "common.hpp"
namespace phm::python {
void bind_features(py::module_& m) { (void)m; }
}
