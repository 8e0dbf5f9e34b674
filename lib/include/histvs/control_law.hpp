#pragma once
// Velocity laws on the normal equations H = L^T L, g = L^T e of any feature
// (MATH.md s.5). Working on (H, g) rather than L keeps the per-frame cost
// independent of the feature's dimension.
#include <string>

#include "histvs/pose.hpp"

namespace histvs {

enum class ControlLaw {
  gauss_newton,         // v = -lambda L^+ e = -lambda H^+ g
  levenberg_marquardt,  // v = -lambda (H + mu diag(H))^-1 g   (paper eq. 5)
};

std::string toString(ControlLaw law);

struct ControlOptions {
  ControlLaw law = ControlLaw::levenberg_marquardt;
  double lambda = 25.0;  // gain, 1/s; lambda dt = 1 at the paper's 25 Hz
  double mu = 1e-3;      // LM damping; larger is closer to steepest descent
  // ViSP's photometric example lowers mu once, after a number of iterations:
  // mu becomes mu_final from iteration mu_switch_iteration on (-1: never).
  int mu_switch_iteration = -1;
  double mu_final = 1e-4;
  // Adaptive damping, driven by the feature error alone (the robot cannot
  // take a step back, so no step is rejected): after an iteration whose
  // error fell, mu *= mu_decrease (down to mu_min); after one whose error
  // rose, mu *= mu_increase (up to mu_max). mu is the starting value. Large
  // first steps from wide offsets are damped, and the damping fades as the
  // error falls, which LM with a fixed mu cannot do: a large fixed mu
  // stalls in ill-conditioned directions, a small one overshoots at first.
  bool adaptive_mu = false;
  double mu_min = 1e-5;
  double mu_max = 1.0;
  double mu_decrease = 0.5;
  double mu_increase = 4.0;

  void validate() const;
  double muAt(int iteration) const {
    return !adaptive_mu && mu_switch_iteration >= 0 && iteration >= mu_switch_iteration ? mu_final : mu;
  }
};

// The camera velocity (v, w) in the camera frame. Throws InvalidArgument if
// H or g is not finite.
Vector6d velocity(const Matrix6d& H, const Vector6d& g, const ControlOptions& options, int iteration = 0);

}  // namespace histvs
