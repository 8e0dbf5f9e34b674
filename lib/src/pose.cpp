#include "histvs/pose.hpp"

#include <cmath>

namespace histvs {

namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& w) {
  Eigen::Matrix3d S;
  S << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return S;
}

// V(w) of exp: t = V v, with the series near theta = 0.
Eigen::Matrix3d leftJacobian(const Eigen::Vector3d& w) {
  const double theta = w.norm();
  const Eigen::Matrix3d W = skew(w);
  double a, b;
  if (theta < 1e-6) {
    a = 0.5 - theta * theta / 24.0;
    b = 1.0 / 6.0 - theta * theta / 120.0;
  } else {
    a = (1 - std::cos(theta)) / (theta * theta);
    b = (theta - std::sin(theta)) / (theta * theta * theta);
  }
  return Eigen::Matrix3d::Identity() + a * W + b * W * W;
}

}  // namespace

Eigen::Matrix3d rotationFromThetaU(const Eigen::Vector3d& thetau) {
  const double theta = thetau.norm();
  if (theta < 1e-12) return Eigen::Matrix3d::Identity() + skew(thetau);
  return Eigen::AngleAxisd(theta, thetau / theta).toRotationMatrix();
}

Eigen::Vector3d thetaUFromRotation(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

Pose poseFromVector(const Vector6d& r) {
  Pose M = Pose::Identity();
  M.linear() = rotationFromThetaU(r.tail<3>());
  M.translation() = r.head<3>();
  return M;
}

Vector6d vectorFromPose(const Pose& M) {
  Vector6d r;
  r.head<3>() = M.translation();
  r.tail<3>() = thetaUFromRotation(M.linear());
  return r;
}

Pose expSE3(const Vector6d& xi) {
  const Eigen::Vector3d w = xi.tail<3>();
  Pose M = Pose::Identity();
  M.linear() = rotationFromThetaU(w);
  M.translation() = leftJacobian(w) * xi.head<3>();
  return M;
}

Vector6d logSE3(const Pose& M) {
  Vector6d xi;
  const Eigen::Vector3d w = thetaUFromRotation(M.linear());
  xi.tail<3>() = w;
  xi.head<3>() = leftJacobian(w).inverse() * M.translation();
  return xi;
}

PoseError poseError(const Pose& M) {
  const Eigen::AngleAxisd aa(M.linear());
  return {M.translation().norm(), std::abs(aa.angle()) * 180.0 / M_PI};
}

}  // namespace histvs
