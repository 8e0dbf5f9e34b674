#include "robot_options.hpp"

#include "histvs/error.hpp"
#include "parse.hpp"

namespace histvs::cli {

sim::RobotSetup RobotArgs::resolved() const {
  sim::RobotSetup s = setup;
  if (!max_velocity.empty()) s.robot.limits.velocity = parseBounds("--max-velocity", max_velocity, "m/s,rad/s");
  if (!max_acceleration.empty())
    s.robot.limits.acceleration = parseBounds("--max-acceleration", max_acceleration, "m/s^2,rad/s^2");
  if (!principal_point.empty())
    std::tie(s.calibration.u0_px, s.calibration.v0_px) = parseRealPair("--principal-point-error", principal_point);
  if (compensate) {
    if (s.servo_delay_frames != 0)
      detail::fail("Options --compensate-delay and --servo-delay both set the delay the servo is told; give one.");
    s.servo_delay_frames = s.robot.delay_frames;
  }
  s.validate();
  return s;
}

void addRobotOptions(CLI::App* c, const std::shared_ptr<RobotArgs>& a) {
  const std::string group = "Robot (docs/real-robot.md)";
  c->add_option("--delay", a->setup.robot.delay_frames,
                "Periods from a frame to the start of the velocity computed from it (fractions allowed; 0: at once)")
      ->group(group);
  c->add_option(
       "--max-velocity", a->max_velocity,
       "Velocity limits, the twist scaled as a whole as vpRobot does: T,R (each translation, each rotation; m/s, "
       "rad/s), six values, or visp (0.2,0.7)")
      ->group(group);
  c->add_option("--max-acceleration", a->max_acceleration,
                "Acceleration limits, the change scaled as a whole: T,R (m/s^2, rad/s^2) or six values")
      ->group(group);
  c->add_option("--actuation-noise", a->setup.robot.actuation_noise,
                "Relative error (sigma) of the robot on each velocity component it applies")
      ->group(group);
  c->add_option("--period-jitter", a->setup.robot.period_jitter,
                "Each control period lasts dt (1 + j u), u uniform in [-1, 1]")
      ->group(group);
  c->add_option("--robot-seed", a->setup.robot.seed, "Seed of the actuation noise and the jitter")->group(group);
  c->add_option("--servo-delay", a->setup.servo_delay_frames,
                "The delay the servo is told and compensates (periods; 0: none)")
      ->group(group);
  c->add_flag("--compensate-delay", a->compensate, "The servo is told the robot's delay (--delay) and compensates it")
      ->group(group);
  c->add_flag_callback(
       "--servo-ignores-limits", [a] { a->setup.servo_knows_limits = false; },
       "The servo is not told the robot's limits (by default it keeps its output within them)")
      ->group(group);
  c->add_option("--focal-error", a->setup.calibration.focal,
                "The servo's focal lengths are the renderer's times (1 + this)")
      ->group(group);
  c->add_option("--principal-point-error", a->principal_point,
                "The servo's principal point is the renderer's plus du,dv (px)")
      ->group(group);
  c->add_option("--depth-error", a->setup.calibration.depth,
                "The servo's constant depth is the true one times (1 + this)")
      ->group(group);
}

}  // namespace histvs::cli
