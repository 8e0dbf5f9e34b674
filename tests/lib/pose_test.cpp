#include <gtest/gtest.h>

#include "histvs/pose.hpp"

using namespace histvs;

TEST(Pose, ExpLogRoundTrip) {
  Vector6d xi;
  xi << 0.1, -0.2, 0.3, 0.4, -0.5, 0.6;
  EXPECT_LT((logSE3(expSE3(xi)) - xi).norm(), 1e-12);
  xi << 1e-9, 2e-9, -1e-9, 1e-10, 0, -2e-10;
  EXPECT_LT((logSE3(expSE3(xi)) - xi).norm(), 1e-18);
}

TEST(Pose, ExpMatchesIntegrationOfConstantTwist) {
  // Integrate dM/dt = M xi^ with many small steps of the first-order map.
  Vector6d xi;
  xi << 0.3, 0.1, -0.2, 0.5, 0.2, -0.4;
  Pose M = Pose::Identity();
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    Pose step = Pose::Identity();
    const Vector6d d = xi / n;
    Eigen::Matrix3d W;
    W << 0, -d(5), d(4), d(5), 0, -d(3), -d(4), d(3), 0;
    step.linear() = Eigen::Matrix3d::Identity() + W;
    step.translation() = d.head<3>();
    M = M * step;
  }
  const Pose E = expSE3(xi);
  EXPECT_LT((M.translation() - E.translation()).norm(), 1e-4);
  EXPECT_LT((M.linear() - E.linear()).norm(), 1e-4);
}

TEST(Pose, VectorRoundTripAndError) {
  Vector6d r;
  r << -0.02, 0.16, 0.06, 16 * M_PI / 180, 1 * M_PI / 180, 0;
  const Pose M = poseFromVector(r);
  EXPECT_LT((vectorFromPose(M) - r).norm(), 1e-12);
  const PoseError e = poseError(M);
  EXPECT_NEAR(e.translation_m, r.head<3>().norm(), 1e-12);
  EXPECT_NEAR(e.rotation_deg, r.tail<3>().norm() * 180 / M_PI, 1e-9);
}
