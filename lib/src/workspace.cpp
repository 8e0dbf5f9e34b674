#include "histvs/workspace.hpp"

#include <algorithm>
#include <cmath>

namespace histvs {

Vector6d holdInBall(const Pose& displacement, const Vector6d& v, double period, double radius) {
  if ((displacement * expSE3(v * period)).translation().norm() <= radius) return v;
  const Eigen::Vector3d p = displacement.translation();
  // With the rotation w fixed, the step's translation t(exp((v, w) T)) is
  // linear in v: M v T, M = V(w T) of the exponential map. The hold works on
  // u = M v, the velocity the centre really moves with.
  Eigen::Matrix3d M;
  for (int i = 0; i < 3; ++i) {
    Vector6d e = Vector6d::Zero();
    e[i] = 1;
    e.tail<3>() = v.tail<3>();
    M.col(i) = expSE3(e * period).translation() / period;
  }
  const Eigen::Vector3d u = M * v.head<3>();
  const Eigen::Vector3d start_seen = displacement.linear().transpose() * p;  // p in the camera's frame
  const double d = p.norm();
  // [workspace-hold]: with n the direction of the centre from the start,
  // u = a n + b (b normal to n), the step ends at distance
  // sqrt((d + a T)^2 + |b T|^2); d + a T is clamped to what puts it on the
  // sphere, on the near side or, for a step across the ball, the far one.
  const Eigen::Vector3d n = d > 0 ? Eigen::Vector3d(start_seen / d) : Eigen::Vector3d(u.normalized());
  const double a = u.dot(n);
  Eigen::Vector3d b = u - a * n;
  if (b.norm() * period > radius) b *= radius / (b.norm() * period);
  const double s = std::sqrt(std::max(0.0, radius * radius - b.squaredNorm() * period * period));
  const Eigen::Vector3d held_u = (std::clamp(d + a * period, -s, s) - d) / period * n + b;
  Vector6d held = v;
  held.head<3>() = M.partialPivLu().solve(held_u);
  return held;
}

}  // namespace histvs
