#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>

#include "histvs/photometric.hpp"
#include "planar_view.hpp"

using namespace histvs;

TEST(Photometric, ErrorVanishesAtTheGoalAndInteractionPredictsSmallMotions) {
  const test::View view = test::paperView(test::Texture::klimt);
  const test::Image des = view.image();
  PhotometricOptions po;
  Photometric ph(po, view.camera, 320, 240);
  ph.setDesired(greyView(des));
  const NormalEquations at_goal = ph.normalEquations(greyView(des), 0.8);
  EXPECT_EQ(at_goal.sum_squared_error, 0.0);
  EXPECT_EQ(at_goal.g.norm(), 0.0);
  EXPECT_EQ(at_goal.count, (320 - 20) * (240 - 20));
  // A third-of-a-pixel step: the predicted image change L dr against the
  // rendered one. The linearisation holds over a fraction of a pixel only,
  // and 8-bit requantisation adds noise of the size of the change itself,
  // so agreement is partial (cos 0.6-0.75 measured); a wrong sign or axis
  // would give a cosine near or below zero.
  Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> L;
  Eigen::VectorXd e;
  ph.interaction(greyView(des), 0.8, L, e);
  for (int axis : {0, 1, 3, 4}) {
    Vector6d d = Vector6d::Zero();
    d(axis) = (axis < 3 ? 0.8 / 386 : 1.0 / 386) / 3;
    const test::Image moved = view.image(expSE3(d));
    Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> L2;
    Eigen::VectorXd e2;
    ph.interaction(greyView(moved), 0.8, L2, e2);
    const Eigen::VectorXd predicted = L * d;
    EXPECT_GT(predicted.dot(e2) / (predicted.norm() * e2.norm()), 0.5) << "axis " << axis;
  }
}

// The robust pass with a carried scale (docs/derivation.md
// [robust-scale-check]) against the same pass without one, over a sequence
// of views closing on the goal with an occluder, as a servo sees them: the
// same normal equations to the bit, for one and two threads and both
// implementations; the carry holds on some frames and not on others, and
// every frame's carried scale is the image's own.
TEST(Photometric, CarriedRobustScaleChangesNoBit) {
  const test::View view = test::paperView(test::Texture::klimt);
  const test::Image des = view.image();
  Vector6d start;
  start << 0.02, -0.015, 0.03, 0.05, -0.04, 0.08;
  for (Implementation impl : {Implementation::simd, Implementation::scalar})
    for (int threads : {1, 2}) {
      PhotometricOptions po;
      po.implementation = impl;
      po.threads = threads;
      Photometric ph(po, view.camera, 320, 240);
      ph.setDesired(greyView(des));
      RobustScaleCarry carry;
      for (int k = 0; k < 24; ++k) {
        test::Image cur = view.image(poseFromVector(start * std::pow(0.8, k)));
        cur.fill(0, 0, 120, 90, 250);  // an occluder
        SCOPED_TRACE("frame " + std::to_string(k) + " threads " + std::to_string(threads));
        const std::optional<kernels::TukeyScale> before = carry.scale;
        const long held = carry.held;
        const NormalEquations fresh = ph.robustNormalEquations(greyView(cur), 0.8),
                              carried = ph.robustNormalEquations(greyView(cur), 0.8, &carry);
        EXPECT_EQ(fresh.H, carried.H);
        EXPECT_EQ(fresh.g, carried.g);
        EXPECT_EQ(fresh.sum_squared_error, carried.sum_squared_error);
        EXPECT_EQ(fresh.count, carried.count);
        EXPECT_EQ(carry.frames, k + 1);
        // The carry now holds this image's scale: it holds when asked again.
        ASSERT_TRUE(carry.scale.has_value());
        const bool same = before && before->median == carry.scale->median && before->mad == carry.scale->mad;
        EXPECT_EQ(carry.held - held, same ? 1 : 0);
        RobustScaleCarry again = carry;
        ph.robustNormalEquations(greyView(cur), 0.8, &again);
        EXPECT_EQ(again.held, carry.held + 1);
      }
      // The views change enough for the scale to move, and little enough near
      // the goal for it to hold.
      EXPECT_GT(carry.held, 0);
      EXPECT_LT(carry.held, carry.frames - 1);
    }
}

// A carried scale that is no image's (a median off by one, not integers,
// NaN, out of range) never holds and never changes the result.
TEST(Photometric, WrongCarriedRobustScaleIsOnlyRejected) {
  const test::View view = test::paperView(test::Texture::klimt);
  const test::Image des = view.image();
  Vector6d d;
  d << 0.01, 0.0, 0.02, 0.0, 0.03, 0.0;
  const test::Image cur = view.image(poseFromVector(d));
  PhotometricOptions po;
  Photometric ph(po, view.camera, 320, 240);
  ph.setDesired(greyView(des));
  RobustScaleCarry own;
  const NormalEquations fresh = ph.robustNormalEquations(greyView(cur), 0.8, &own);
  ASSERT_TRUE(own.scale.has_value());
  const kernels::TukeyScale truth = *own.scale;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& [median, mad] : {std::pair{truth.median + 1, truth.mad}, std::pair{truth.median, truth.mad + 1},
                                    std::pair{truth.median + 0.5, truth.mad}, std::pair{nan, truth.mad},
                                    std::pair{truth.median, nan}, std::pair{1000.0, truth.mad},
                                    std::pair{truth.median, -1.0}}) {
    SCOPED_TRACE(std::to_string(median) + ", " + std::to_string(mad));
    RobustScaleCarry carry;
    carry.scale = kernels::TukeyScale{median, mad, 1.0};
    const NormalEquations got = ph.robustNormalEquations(greyView(cur), 0.8, &carry);
    EXPECT_EQ(carry.held, 0);
    EXPECT_EQ(carry.scale->median, truth.median);
    EXPECT_EQ(carry.scale->mad, truth.mad);
    EXPECT_EQ(carry.scale->cut, truth.cut);
    EXPECT_EQ(got.H, fresh.H);
    EXPECT_EQ(got.g, fresh.g);
  }
}
