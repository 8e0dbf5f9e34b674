#include <gtest/gtest.h>

#include "histvs/photometric.hpp"
#include "test_scenes.hpp"

using namespace histvs;

TEST(Photometric, ErrorVanishesAtTheGoalAndInteractionPredictsSmallMotions) {
  const test::View view = test::paperView(test::Texture::klimt);
  const cv::Mat des = view.image();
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
    const cv::Mat moved = view.image(expSE3(d));
    Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> L2;
    Eigen::VectorXd e2;
    ph.interaction(greyView(moved), 0.8, L2, e2);
    const Eigen::VectorXd predicted = L * d;
    EXPECT_GT(predicted.dot(e2) / (predicted.norm() * e2.norm()), 0.5) << "axis " << axis;
  }
}
