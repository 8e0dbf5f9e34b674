// The simulator's robot (docs/real-robot.md): the robot that carries the
// camera (RobotOptions), the servo's calibration errors, and both together
// (RobotSetup, a Scenario's `robot`).
#include "histvs_sim/plant/robot_setup.hpp"
#include "sim_bindings.hpp"

namespace histvs::python {

void bindRobotSetup(py::module_& m) {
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
