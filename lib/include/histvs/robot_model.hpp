#pragma once
// What the servo knows of the robot that carries the camera: how long each
// velocity it sends is applied, how many periods late the robot starts to
// apply it, and the robot's velocity limits. Told the delay, the servo
// predicts where the velocities already sent will have taken the camera
// (docs/derivation.md [delay-predictor]); told the limits, it saturates its
// own output (docs/derivation.md [velocity-saturation],
// [acceleration-limit]) so that its rules see what the robot applies.
#include "histvs/velocity_limits.hpp"

namespace histvs {

struct RobotModel {
  // The control period, seconds: each velocity is applied this long.
  double period_s = 0.04;
  // Periods between the instant a frame is taken and the instant the
  // velocity computed from it starts to be applied (0: at once, as the
  // simulator does by default; 1: a frame late, as a camera's exposure and
  // transfer plus a controller's cycle make it). Fractions are allowed.
  double delay_frames = 0;
  VelocityLimits limits;

  // Throws InvalidArgument naming the first bad field.
  void validate() const;
};

}  // namespace histvs
