// The simulator's part of the histvs Python module, bound after the
// library's: the simulated robot, method files, renderers, scenarios,
// studies, the native loop and recorded sequences.
#include "sim_bindings.hpp"

namespace histvs::python {

void bindSimulator(py::module_& m) {
  m.attr("has_simulator") = true;
  bindRobotSetup(m);
  bindMethodFiles(m);
  bindRenderers(m);
  bindScenarios(m);
  bindStudies(m);
  bindTiming(m);
  bindRecordings(m);
}

}  // namespace histvs::python
