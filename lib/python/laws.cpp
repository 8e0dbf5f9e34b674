// The velocity laws on the normal equations (docs/derivation.md
// [gauss-newton], [levenberg-marquardt], [mu-schedule], [adaptive-mu]):
// stateless (velocity) or with the damping state a run needs (VelocityLaw).
#include "bindings.hpp"
#include "fields.hpp"
#include "histvs/report.hpp"

namespace histvs::python {

void bindLaws(py::module_& m) {
  py::class_<ControlOptions> c(m, "ControlOptions", "A velocity law, its gain and its damping schedule.");
  c.def(py::init<>(), "Levenberg-Marquardt, lambda = 7.5 (lambda dt = 0.3 at 25 Hz), mu = 1e-3.")
      .def("validate", &ControlOptions::validate, "Raises ValueError naming the first bad field.")
      .def("to_json", [](const ControlOptions& o) { return toPython(toJson(o)); }, "Every option, as a dict.")
      .def("mu_at", &ControlOptions::muAt, py::arg("iteration"), "The scheduled damping at an iteration.");
  bindFields(c);
  copyable(c);

  m.def(
      "velocity",
      [](const Matrix6d& H, const Vector6d& g, ControlLaw law, double lambda, double mu) {
        py::gil_scoped_release nogil;
        return velocity(H, g, law, lambda, mu);
      },
      py::arg("H"), py::arg("g"), py::arg("law") = ControlLaw::levenberg_marquardt,
      py::arg("lambda_") = ControlOptions{}.lambda,
      py::arg("mu") = 1e-3,
      "The camera velocity (vx, vy, vz, wx, wy, wz) for normal equations H (6 x 6) and g (6): "
      "-lambda H^+ g (gauss-newton) or -lambda (H + mu diag(H))^-1 g (levenberg-marquardt). Raises ValueError if "
      "H or g is not finite.");
  m.def(
      "velocity",
      [](const NormalEquations& ne, const ControlOptions& options, int iteration) {
        py::gil_scoped_release nogil;
        return velocity(ne.H, ne.g, options, iteration);
      },
      py::arg("equations"), py::arg("options") = ControlOptions{}, py::arg("iteration") = 0,
      "The velocity for NormalEquations under a law's options and its scheduled damping at an iteration "
      "(stateless: adaptive damping needs VelocityLaw).");

  py::class_<VelocityLaw>(m, "VelocityLaw", "A velocity law with its state: the mu schedule and adaptive damping.")
      .def(py::init<const ControlOptions&>(), py::arg("options") = ControlOptions{}, "A law; raises ValueError on bad options.")
      .def("reset", &VelocityLaw::reset, "Forget the errors seen: the next step starts from options.mu.")
      .def(
          "step",
          [](VelocityLaw& law, const NormalEquations& ne, int iteration, int stage) {
            py::gil_scoped_release nogil;
            return law.step(ne, iteration, stage);
          },
          py::arg("equations"), py::arg("iteration"), py::arg("stage") = 0,
          "The velocity for the normal equations of an iteration, evaluated by a stage (a new stage restarts "
          "adaptive damping).")
      .def_property_readonly("mu", &VelocityLaw::mu, "The damping the last step used.")
      .def_property_readonly("options", &VelocityLaw::options, "The law's options (a copy).");
}

}  // namespace histvs::python
