#pragma once
// The robot's side of a simulated run (docs/real-robot.md): the robot that
// carries the camera, what the servo is told of it, and how far what the
// servo is given of the camera and the depth is from the truth.
#include <nlohmann/json.hpp>

#include "histvs_sim/plant/calibration_error.hpp"
#include "histvs_sim/plant/simulated_robot.hpp"

namespace histvs::sim {

struct RobotSetup {
  RobotOptions robot;
  // The delay the servo compensates (periods; 0: none), and whether it
  // keeps its output within the robot's limits.
  double servo_delay_frames = 0;
  bool servo_knows_limits = true;
  CalibrationError calibration;

  // Throws InvalidArgument naming the first bad field.
  void validate() const;
  // What the servo knows of the robot, for a loop of period dt.
  RobotModel servoModel(double dt) const;
};

// As the reports and study.json record it, and back (absent keys keep their
// defaults, so that studies written before it read as ideal robots).
nlohmann::json toJson(const RobotSetup& r);
RobotSetup robotSetupFromJson(const nlohmann::json& j);

}  // namespace histvs::sim
