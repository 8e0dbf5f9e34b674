// The histvs Python module (_histvs, re-exported by the histvs package): the
// library's bindings (lib/python), then the simulator's (sim/python) when
// the module is built with it.
// Errors keep the library's sentence, in Python's terms (messages.cpp):
// histvs::InvalidArgument (bad input) becomes ValueError, every other
// exception RuntimeError.
#include "bindings.hpp"

namespace py = pybind11;

namespace histvs::python {
namespace {

template <class E>
void addSpellings(py::dict& d, const char* name) {
  d[name] = names<E>();
}

}  // namespace
}  // namespace histvs::python

PYBIND11_MODULE(_histvs, m) {
  namespace hp = histvs::python;
  m.doc() =
      "histvs: direct visual servoing from multiple intensity histograms (Bateux & Marchand, ICRA 2015). "
      "Servo, features, velocity laws and replay; with the simulator (has_simulator), renderers, scenarios and "
      "studies. Images are NumPy arrays read in place.";
  m.attr("__version__") = HISTVS_VERSION;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const histvs::InvalidArgument& e) {
      PyErr_SetString(PyExc_ValueError, hp::pythonSentence(e.what()).c_str());
    }
  });
  // pybind11 fills its table of NumPy's C API on the first array it makes,
  // importing NumPy under a static guard: two threads that made their first
  // arrays at once deadlocked (one held the guard and waited for the GIL,
  // the other held the GIL and waited at the guard). Filled here, at import,
  // under the GIL of the one thread that imports.
  (void)py::array_t<double>(0);
  hp::bindGeometry(m);
  hp::bindFeatures(m);
  hp::bindLaws(m);
  hp::bindRobot(m);
  hp::bindMethods(m);
  hp::bindServo(m);
  hp::bindLoop(m);
  hp::bindReplay(m);
  hp::bindSimulator(m);

  m.def(
      "spellings",
      [] {
        py::dict d;
        hp::addSpellings<histvs::kernels::GradientFilter>(d, "gradient");
        hp::addSpellings<histvs::kernels::JacobianForm>(d, "jacobian");
        hp::addSpellings<histvs::WindowShape>(d, "window");
        hp::addSpellings<histvs::HistogramLaw>(d, "histogram_law");
        hp::addSpellings<histvs::ControlLaw>(d, "control_law");
        hp::addSpellings<histvs::DepthMode>(d, "depth");
        hp::addSpellings<histvs::Implementation>(d, "implementation");
        hp::addSpellings<histvs::StageKind>(d, "stage_kind");
        hp::addSpellings<histvs::ColourSpace>(d, "colour_space");
        hp::addSpellings<histvs::FeatureWeighting>(d, "feature_weighting");
        hp::addSpellings<histvs::MiHessian>(d, "mi_hessian");
        hp::addSpellings<histvs::MiHessianForm>(d, "mi_hessian_form");
        hp::addSpellings<histvs::ServoStatus>(d, "status");
        return d;
      },
      "Every enum's spellings (histvs/names.hpp), the only values its fields take: a dict of kind -> list of str.");
}
