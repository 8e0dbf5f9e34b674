#pragma once
// What a robot does to the velocity it is sent: it bounds each component,
// and it bounds how fast the velocity changes (docs/derivation.md
// [velocity-saturation], [acceleration-limit]). ViSP's vpRobot scales the
// whole twist by one factor so that every component is within its bound,
// which keeps the direction; both limits here do the same.
#include <limits>

#include "histvs/pose.hpp"

namespace histvs {

struct VelocityLimits {
  // Bounds on |v_i|: vx, vy, vz in m/s, wx, wy, wz in rad/s (+inf: none).
  Vector6d velocity = Vector6d::Constant(std::numeric_limits<double>::infinity());
  // Bounds on |dv_i / dt|: m/s^2 and rad/s^2 (+inf: none).
  Vector6d acceleration = Vector6d::Constant(std::numeric_limits<double>::infinity());

  // vpRobot's defaults: 0.2 m/s on each translation, 0.7 rad/s on each
  // rotation, no acceleration limit.
  static VelocityLimits visp();
  // The same bound on the three translations and on the three rotations.
  static VelocityLimits uniform(double translation, double rotation);

  bool any() const;
  // Throws InvalidArgument naming the first bound that is not positive.
  void validate() const;
};

// v scaled by the largest factor in (0, 1] that brings every |v_i| within
// max_i (vpRobot::saturateVelocities).                 [velocity-saturation]
Vector6d saturateVelocity(const Vector6d& v, const Vector6d& max);

// What the robot applies for the next dt seconds when it runs at `previous`
// and is sent `target`: the target saturated, then the change from
// `previous` scaled so that no component changes faster than its
// acceleration bound.                                    [acceleration-limit]
Vector6d limitVelocity(const Vector6d& target, const Vector6d& previous, double dt, const VelocityLimits& limits);

}  // namespace histvs
