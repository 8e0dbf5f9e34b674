#pragma once
// Poses and the SE(3) exponential and logarithm (docs/derivation.md [pose-error], [exp-map]).
#include <Eigen/Geometry>

namespace histvs {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Pose = Eigen::Isometry3d;

// Rotation from a theta-u vector (axis times angle, radians).
Eigen::Matrix3d rotationFromThetaU(const Eigen::Vector3d& thetau);
Eigen::Vector3d thetaUFromRotation(const Eigen::Matrix3d& R);

// Pose from (tx, ty, tz, theta-u x, y, z); translation in metres, angles in radians.
Pose poseFromVector(const Vector6d& r);
Vector6d vectorFromPose(const Pose& M);

// exp of the twist xi = (v, w), as ViSP's vpExponentialMap::direct with dt = 1:
// the displacement of a frame moving at constant screw xi for unit time.
Pose expSE3(const Vector6d& xi);
Vector6d logSE3(const Pose& M);

struct PoseError {
  double translation_m = 0;
  double rotation_deg = 0;
};

// Size of the displacement M (translation norm, rotation angle).
PoseError poseError(const Pose& M);

}  // namespace histvs
