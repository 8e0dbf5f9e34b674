#include "histvs_sim/plant/robot_setup.hpp"

#include <cmath>
#include <limits>

#include "histvs/error.hpp"
#include "histvs/report.hpp"

namespace histvs::sim {

void RobotSetup::validate() const {
  robot.validate();
  if (!(std::isfinite(servo_delay_frames) && servo_delay_frames >= 0 && servo_delay_frames <= 16))
    detail::fail("The delay the servo is told must be in [0, 16] frames, got ", servo_delay_frames, ".");
  calibration.validate();
}

RobotModel RobotSetup::servoModel(double dt) const {
  RobotModel m;
  m.period_s = dt;
  m.delay_frames = servo_delay_frames;
  if (servo_knows_limits) m.limits = robot.limits;
  return m;
}

namespace {

Vector6d boundsFromJson(const nlohmann::json& j) {
  Vector6d b;
  if (!j.is_array() || j.size() != 6) detail::fail("A robot limit must be an array of 6 numbers or nulls.");
  for (int i = 0; i < 6; ++i)
    b(i) = j[static_cast<std::size_t>(i)].is_null() ? std::numeric_limits<double>::infinity()
                                                    : j[static_cast<std::size_t>(i)].get<double>();
  return b;
}

}  // namespace

nlohmann::json toJson(const RobotSetup& r) {
  return {{"delay_frames", r.robot.delay_frames},
          {"limits", toJson(r.robot.limits)},
          {"actuation_noise", r.robot.actuation_noise},
          {"period_jitter", r.robot.period_jitter},
          {"seed", r.robot.seed},
          {"servo_delay_frames", r.servo_delay_frames},
          {"servo_knows_limits", r.servo_knows_limits},
          {"calibration",
           {{"focal", r.calibration.focal},
            {"principal_point_px", {r.calibration.u0_px, r.calibration.v0_px}},
            {"depth", r.calibration.depth}}}};
}

RobotSetup robotSetupFromJson(const nlohmann::json& j) {
  RobotSetup r;
  try {
    r.robot.delay_frames = j.value("delay_frames", 0.0);
    if (j.contains("limits")) {
      r.robot.limits.velocity = boundsFromJson(j.at("limits").at("velocity"));
      r.robot.limits.acceleration = boundsFromJson(j.at("limits").at("acceleration"));
    }
    r.robot.actuation_noise = j.value("actuation_noise", 0.0);
    r.robot.period_jitter = j.value("period_jitter", 0.0);
    r.robot.seed = j.value("seed", 1ull);
    r.servo_delay_frames = j.value("servo_delay_frames", 0.0);
    r.servo_knows_limits = j.value("servo_knows_limits", true);
    if (j.contains("calibration")) {
      const nlohmann::json& c = j.at("calibration");
      r.calibration.focal = c.value("focal", 0.0);
      r.calibration.u0_px = c.at("principal_point_px").at(0);
      r.calibration.v0_px = c.at("principal_point_px").at(1);
      r.calibration.depth = c.value("depth", 0.0);
    }
  } catch (const nlohmann::json::exception& e) {
    detail::fail("The robot set-up's description is malformed: ", e.what());
  }
  r.validate();
  return r;
}

}  // namespace histvs::sim
