#include <gtest/gtest.h>

#include "histvs/control_law.hpp"

using namespace histvs;

TEST(ControlLaw, GaussNewtonIsThePseudoInverseStep) {
  Eigen::Matrix<double, 40, 6> L = Eigen::Matrix<double, 40, 6>::Random();
  Eigen::Matrix<double, 40, 1> e = Eigen::Matrix<double, 40, 1>::Random();
  ControlOptions o;
  o.law = ControlLaw::gauss_newton;
  o.lambda = 2.0;
  const Vector6d v = velocity(L.transpose() * L, L.transpose() * e, o);
  const Vector6d expected = -2.0 * L.completeOrthogonalDecomposition().solve(e);
  EXPECT_LT((v - expected).norm(), 1e-9 * expected.norm());
}

TEST(ControlLaw, LevenbergMarquardtDampsTheDiagonal) {
  Matrix6d H = Matrix6d::Identity() * 4;
  H(0, 1) = H(1, 0) = 1;
  Vector6d g = Vector6d::Ones();
  ControlOptions o;
  o.lambda = 1;
  o.mu = 0.5;
  const Vector6d v = velocity(H, g, o);
  Matrix6d A = H;
  A.diagonal() *= 1.5;
  EXPECT_LT((v + A.inverse() * g).norm(), 1e-12);
  o.mu_switch_iteration = 10;
  o.mu_final = 0;
  EXPECT_LT((velocity(H, g, o, 10) + H.inverse() * g).norm(), 1e-12);
}

TEST(ControlLaw, SingularHessianStillGivesTheMinimumNormStep) {
  Matrix6d H = Matrix6d::Zero();
  H(0, 0) = 2;
  Vector6d g = Vector6d::Zero();
  g(0) = 4;
  ControlOptions o;
  o.law = ControlLaw::gauss_newton;
  o.lambda = 1;
  const Vector6d v = velocity(H, g, o);
  EXPECT_NEAR(v(0), -2, 1e-12);
  EXPECT_NEAR(v.tail<5>().norm(), 0, 1e-12);
}
