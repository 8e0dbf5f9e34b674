// The robot's side of a loop (docs/real-robot.md): what the servo knows of
// the robot (RobotModel: period, delay, limits) and the limits' arithmetic
// as vpRobot does it. The simulated robot is the simulator's part
// (sim/python/robot_setup.cpp).
#include "bindings.hpp"
#include "histvs/report.hpp"

namespace histvs::python {

void bindRobot(py::module_& m) {
  py::class_<VelocityLimits> l(m, "VelocityLimits",
                               "Per-component bounds on the velocity and on its change, the twist scaled as a whole "
                               "as vpRobot does (docs/derivation.md [velocity-saturation], [acceleration-limit]).");
  l.def(py::init<>(), "No limit (+inf everywhere).")
      .def_readwrite("velocity", &VelocityLimits::velocity,
                     "Bounds on |vx|, |vy|, |vz| (m/s) and |wx|, |wy|, |wz| (rad/s); inf: none.")
      .def_readwrite("acceleration", &VelocityLimits::acceleration, "Bounds on |dv/dt| (m/s^2, rad/s^2); inf: none.")
      .def_static("visp", &VelocityLimits::visp, "vpRobot's defaults: 0.2 m/s and 0.7 rad/s on each component.")
      .def_static("uniform", &VelocityLimits::uniform, py::arg("translation"), py::arg("rotation"),
                  "The same bound on the three translations and on the three rotations.")
      .def("any", &VelocityLimits::any, "Whether any bound is finite.")
      .def("validate", &VelocityLimits::validate, "Raises ValueError naming the first bound that is not positive.")
      .def(
          "to_json", [](const VelocityLimits& x) { return toPython(toJson(x)); }, "The bounds (None where none).");
  copyable(l);
  m.def("saturate_velocity", &saturateVelocity, py::arg("velocity"), py::arg("max"),
        "The velocity scaled by the largest factor in (0, 1] that brings every component within its bound "
        "(vpRobot::saturateVelocities).");
  m.def("limit_velocity", &limitVelocity, py::arg("target"), py::arg("previous"), py::arg("dt"), py::arg("limits"),
        "What a robot running at `previous` applies for dt when sent `target`: saturated, then its change scaled "
        "within the acceleration bounds.");

  py::class_<RobotModel> r(m, "RobotModel",
                           "What the servo knows of the robot: the control period, the delay it compensates "
                           "(periods) and the limits it keeps its output within (robot_model.hpp).");
  r.def(py::init<>(), "A period of 0.04 s, no delay, no limits.")
      .def_readwrite("period_s", &RobotModel::period_s, "Each velocity is applied this long, s.")
      .def_readwrite("delay_frames", &RobotModel::delay_frames,
                     "Periods between a frame and the start of the velocity computed from it (fractions allowed).")
      .def_readwrite("limits", &RobotModel::limits, "The VelocityLimits.")
      .def("validate", &RobotModel::validate, "Raises ValueError naming the first bad field.")
      .def(
          "to_json", [](const RobotModel& x) { return toPython(toJson(x)); }, "As a dict.");
  copyable(r);
}

}  // namespace histvs::python
