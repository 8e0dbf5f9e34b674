#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "histvs/workspace.hpp"

using namespace histvs;

namespace {

constexpr double kT = 0.04;

double reach(const Pose& d, const Vector6d& v) { return (d * expSE3(v * kT)).translation().norm(); }

Pose at(const Eigen::Vector3d& t, const Vector6d& turn = Vector6d::Zero()) {
  Pose p = expSE3(turn);
  p.translation() = t;
  return p;
}

}  // namespace

TEST(WorkspaceHold, AVelocityThatStaysInsideIsSentAsItIs) {
  Vector6d v;
  v << 0.1, -0.05, 0.2, 0.3, -0.1, 0.2;
  const Pose d = at({0.02, 0.01, -0.03});
  ASSERT_LT(reach(d, v), 0.1);
  EXPECT_EQ(holdInBall(d, v, kT, 0.1), v);
}

TEST(WorkspaceHold, OnTheSphereTheOutwardPartIsCutAndTheTangentialPartKept) {
  // The camera on the sphere (R = 0.1 m along x), not turned: the law asks
  // to go out along x and sideways along y.
  const Pose d = at({0.1, 0, 0});
  Vector6d v = Vector6d::Zero();
  v << 0.2, 0.1, 0, 0, 0, 0;
  const Vector6d held = holdInBall(d, v, kT, 0.1);
  EXPECT_LE(reach(d, held), 0.1 + 1e-12);
  EXPECT_NEAR(reach(d, held), 0.1, 1e-12);
  // Sideways it moves on as asked, and inward by what the sphere's
  // curvature asks of a 4 mm step: R - sqrt(R^2 - (4 mm)^2).
  EXPECT_NEAR(held[1], 0.1, 1e-12) << held.transpose();
  EXPECT_NEAR(held[0] * kT, -(0.1 - std::sqrt(0.01 - 0.004 * 0.004)), 1e-12) << held.transpose();
  EXPECT_EQ(held[2], 0.0);
}

TEST(WorkspaceHold, TheOutwardDirectionIsTheStartsOneSeenFromTheTurnedCamera) {
  // The camera is turned 90 deg about z: its x axis points along the
  // start's y. The centre is at +y on the sphere, so the camera's +x is
  // outward and its -x inward.
  Vector6d turn = Vector6d::Zero();
  turn[5] = M_PI / 2;
  const Pose d = at({0, 0.1, 0}, turn);
  Vector6d out = Vector6d::Zero(), in = Vector6d::Zero();
  out[0] = 0.2;
  in[0] = -0.2;
  EXPECT_EQ(holdInBall(d, in, kT, 0.1), in);
  const Vector6d held = holdInBall(d, out, kT, 0.1);
  EXPECT_NEAR(held.head<3>().norm(), 0, 1e-12) << held.transpose();
}

TEST(WorkspaceHold, FromTheStartAStepLongerThanTheRadiusEndsOnTheSphere) {
  Vector6d v = Vector6d::Zero();
  v << 0, 0, 5, 0, 0, 0;  // 0.2 m in one period
  const Vector6d held = holdInBall(Pose::Identity(), v, kT, 0.1);
  EXPECT_NEAR(reach(Pose::Identity(), held), 0.1, 1e-9);
  EXPECT_NEAR(held[2], 2.5, 1e-9);
}

TEST(WorkspaceHold, ACameraOutsideIsSentBackAndTheRotationIsNeverTouched) {
  const Pose d = at({0.12, 0, 0});
  Vector6d v;
  v << 0.1, 0.05, 0, 0.2, -0.3, 0.5;
  const Vector6d held = holdInBall(d, v, kT, 0.1);
  EXPECT_LT(reach(d, held), 0.12);
  EXPECT_EQ(held.tail<3>(), v.tail<3>());
}

TEST(WorkspaceHold, NoStepEverEndsOutsideFromInsideWhateverTheTurn) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int held = 0;
  for (int k = 0; k < 2000; ++k) {
    Vector6d turn, v;
    for (int i = 0; i < 6; ++i) {
      turn[i] = u(rng);
      v[i] = (i < 3 ? 2.5 : 2.0) * u(rng);  // up to 10 cm a period
    }
    Eigen::Vector3d t(u(rng), u(rng), u(rng));
    t *= 0.1 * std::abs(u(rng)) / t.norm();
    const Pose d = at(t, turn);
    const Vector6d h = holdInBall(d, v, kT, 0.1);
    ASSERT_LE(reach(d, h), 0.1 + 1e-12) << "draw " << k;
    ASSERT_EQ(h.tail<3>(), v.tail<3>()) << "draw " << k;
    // A held step ends on the sphere, not short of it.
    if (h != v) {
      ASSERT_NEAR(reach(d, h), 0.1, 1e-9) << "draw " << k;
    }
    held += h != v;
  }
  EXPECT_GT(held, 200);  // the draws test the hold, not only the pass-through
}
