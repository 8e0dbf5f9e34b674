// The module built without the simulator (HISTVS_BUILD_SIM off): the
// library's bindings alone.
#include "bindings.hpp"

namespace histvs::python {

void bindSimulator(py::module_& m) { m.attr("has_simulator") = false; }

}  // namespace histvs::python
