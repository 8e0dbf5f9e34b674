#pragma once
// What every feature hands the velocity law: the normal equations of its
// error, H = L^T L and g = L^T e, accumulated without forming L
// (docs/derivation.md [normal-equations]).
#include "histvs/pose.hpp"

namespace histvs {

struct NormalEquations {
  Matrix6d H = Matrix6d::Zero();  // L^T L
  Vector6d g = Vector6d::Zero();  // L^T e
  double sum_squared_error = 0;   // |e|^2
  long count = 0;                 // rows of e
  // The figure the servo records and its stopping rules watch: sum of rho_k
  // for histograms, the mean squared intensity error for the photometric
  // feature.
  double feature_error = 0;
};

}  // namespace histvs
