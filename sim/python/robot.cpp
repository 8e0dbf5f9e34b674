// The robot's side of a loop (docs/real-robot.md): what the servo knows of
// the robot (RobotModel: period, delay, limits) and the limits' arithmetic
// as vpRobot does it; in the simulator, the robot that carries the camera
// (RobotOptions), the servo's calibration errors, and both together
// (RobotSetup, a Scenario's `robot`).
#include "bindings.hpp"
#include "histvs/report.hpp"
#include "histvs_sim/plant/robot_setup.hpp"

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

  py::class_<sim::RobotOptions> ro(m, "RobotOptions",
                                   "The simulated robot: delay, limits, actuation noise, period jitter "
                                   "(simulated_robot.hpp).");
  ro.def(py::init<>(), "The ideal robot: at once, exact, unbounded.")
      .def_readwrite("delay_frames", &sim::RobotOptions::delay_frames,
                     "Periods from a frame to the start of the velocity computed from it.")
      .def_readwrite("limits", &sim::RobotOptions::limits, "The VelocityLimits it saturates with.")
      .def_readwrite("actuation_noise", &sim::RobotOptions::actuation_noise,
                     "Relative error (sigma) on each component it applies.")
      .def_readwrite("period_jitter", &sim::RobotOptions::period_jitter,
                     "Each period lasts dt (1 + j u), u in [-1, 1].")
      .def_readwrite("seed", &sim::RobotOptions::seed, "Seed of the noise and the jitter.")
      .def("ideal", &sim::RobotOptions::ideal, "Whether it applies each velocity at once and exactly.")
      .def("validate", &sim::RobotOptions::validate, "Raises ValueError naming the first bad field.");
  copyable(ro);

  py::class_<sim::CalibrationError> c(m, "CalibrationError",
                                      "How far what the servo is given is from the truth: focal lengths times "
                                      "(1 + focal), principal point plus (u0_px, v0_px), constant depth times "
                                      "(1 + depth).");
  c.def(py::init<>(), "None.")
      .def_readwrite("focal", &sim::CalibrationError::focal, "Relative focal-length error.")
      .def_readwrite("u0_px", &sim::CalibrationError::u0_px, "Principal-point error along u, px.")
      .def_readwrite("v0_px", &sim::CalibrationError::v0_px, "Principal-point error along v, px.")
      .def_readwrite("depth", &sim::CalibrationError::depth, "Relative error of the constant depth.")
      .def("any", &sim::CalibrationError::any, "Whether any is set.")
      .def("validate", &sim::CalibrationError::validate, "Raises ValueError naming the first bad field.")
      .def("believed_camera", &sim::CalibrationError::believedCamera, py::arg("truth"),
           "The Camera the servo is given for the true one.")
      .def("believed_depth", &sim::CalibrationError::believedDepth, py::arg("z"), "The depth the servo is given.");
  copyable(c);

  py::class_<sim::RobotSetup> s(m, "RobotSetup",
                                "A run's robot: the simulated robot, what the servo is told of it, and its "
                                "calibration errors (robot_setup.hpp).");
  s.def(py::init<>(), "The ideal robot, a servo told nothing, no calibration error.")
      .def_readwrite("robot", &sim::RobotSetup::robot, "The RobotOptions of the robot that carries the camera.")
      .def_readwrite("servo_delay_frames", &sim::RobotSetup::servo_delay_frames,
                     "The delay the servo is told and compensates (periods).")
      .def_readwrite("servo_knows_limits", &sim::RobotSetup::servo_knows_limits,
                     "Whether the servo keeps its output within the robot's limits.")
      .def_readwrite("calibration", &sim::RobotSetup::calibration, "The CalibrationError.")
      .def("servo_model", &sim::RobotSetup::servoModel, py::arg("dt"),
           "The RobotModel the servo is given, for a loop of period dt.")
      .def("validate", &sim::RobotSetup::validate, "Raises ValueError naming the first bad field.")
      .def(
          "to_json", [](const sim::RobotSetup& x) { return toPython(sim::toJson(x)); }, "As reports record it.");
  copyable(s);
}

}  // namespace histvs::python
