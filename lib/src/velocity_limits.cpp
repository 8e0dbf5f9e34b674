#include "histvs/velocity_limits.hpp"

#include <cmath>

#include "histvs/error.hpp"

namespace histvs {

VelocityLimits VelocityLimits::visp() { return uniform(0.2, 0.7); }

VelocityLimits VelocityLimits::uniform(double translation, double rotation) {
  VelocityLimits l;
  l.velocity << translation, translation, translation, rotation, rotation, rotation;
  return l;
}

bool VelocityLimits::any() const {
  for (int i = 0; i < 6; ++i)
    if (std::isfinite(velocity(i)) || std::isfinite(acceleration(i))) return true;
  return false;
}

void VelocityLimits::validate() const {
  static const char* const kAxis[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};
  for (int i = 0; i < 6; ++i) {
    if (!(velocity(i) > 0))
      detail::fail("The velocity limit on ", kAxis[i], " must be positive (+inf for none), got ", velocity(i), ".");
    if (!(acceleration(i) > 0))
      detail::fail("The acceleration limit on ", kAxis[i], " must be positive (+inf for none), got ", acceleration(i),
                   ".");
  }
}

namespace {

// The largest factor in (0, 1] with |s x_i| <= max_i for every i.
double scaleWithin(const Vector6d& x, const Vector6d& max) {
  double s = 1;
  for (int i = 0; i < 6; ++i) {
    const double a = std::abs(x(i));
    if (a > max(i)) s = std::min(s, max(i) / a);
  }
  return s;
}

}  // namespace

Vector6d saturateVelocity(const Vector6d& v, const Vector6d& max) { return v * scaleWithin(v, max); }

Vector6d limitVelocity(const Vector6d& target, const Vector6d& previous, double dt, const VelocityLimits& limits) {
  const Vector6d v = saturateVelocity(target, limits.velocity);
  const Vector6d change = v - previous;
  // Both ends lie in the box of velocity limits, so every point between does.
  return previous + change * scaleWithin(change, limits.acceleration * dt);
}

}  // namespace histvs
