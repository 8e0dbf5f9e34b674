#pragma once
// Velocity laws on the normal equations H = L^T L, g = L^T e of any feature
// (docs/derivation.md [gauss-newton], [levenberg-marquardt]). Working on
// (H, g) rather than L keeps the per-frame cost independent of the
// feature's dimension.
#include "histvs/names.hpp"
#include "histvs/normal_equations.hpp"

namespace histvs {

enum class ControlLaw : int {
  gauss_newton,         // v = -lambda L^+ e = -lambda H^+ g
  levenberg_marquardt,  // v = -lambda (H + mu diag(H))^-1 g   (the paper's eq. 5)
};

struct ControlOptions {
  ControlLaw law = ControlLaw::levenberg_marquardt;
  // Gain, 1/s. lambda dt = 0.3 at 25 Hz: the loop converges with 0, 1 or 2
  // periods of delay the servo is not told of, with room for an
  // interaction matrix 1.5 times off (docs/derivation.md [delay-stability]);
  // the paper's 25 (lambda dt = 1, deadbeat) oscillates a frame late.
  double lambda = 7.5;
  double mu = 1e-3;      // LM damping; larger is closer to steepest descent
  // ViSP's photometric example lowers mu once, after a number of iterations:
  // mu becomes mu_final from iteration mu_switch_iteration on (-1: never).
  int mu_switch_iteration = -1;
  double mu_final = 1e-4;
  // Adaptive damping, driven by the feature error alone (the robot cannot
  // take a step back, so no step is rejected; docs/derivation.md
  // [adaptive-mu]): after an iteration whose error fell, mu *= mu_decrease
  // (down to mu_min); after one whose error rose, mu *= mu_increase (up to
  // mu_max). mu is the starting value, and each stage starts from it again.
  bool adaptive_mu = false;
  double mu_min = 1e-5;
  double mu_max = 1.0;
  double mu_decrease = 0.5;
  double mu_increase = 4.0;
  // The servo scales the velocity down, keeping its direction, so that one
  // period moves the camera by at most max_step Z and turns it by at most
  // max_step radians (0: no bound; docs/derivation.md [step-bound]). The
  // features are linear over much less; a larger step only comes from
  // normal equations that do not know the motion (a view without texture,
  // a depth of nothing).
  double max_step = 0.25;

  // Throws InvalidArgument naming the first bad field.
  void validate() const;
  // The scheduled damping at an iteration (adaptive damping aside).
  double muAt(int iteration) const {
    return !adaptive_mu && mu_switch_iteration >= 0 && iteration >= mu_switch_iteration ? mu_final : mu;
  }
};

// The camera velocity (v, w) in the camera frame for a given damping mu
// (ignored by Gauss-Newton). Throws InvalidArgument if H or g is not finite.
Vector6d velocity(const Matrix6d& H, const Vector6d& g, ControlLaw law, double lambda, double mu);
// The same with the options' scheduled damping at `iteration`. Stateless:
// adaptive damping needs the errors of the iterations before, which
// VelocityLaw keeps.
Vector6d velocity(const Matrix6d& H, const Vector6d& g, const ControlOptions& options, int iteration = 0);

// The law with its state: the mu schedule and the adaptive damping.
class VelocityLaw {
 public:
  explicit VelocityLaw(const ControlOptions& options = {});
  // Forget the errors seen: the next step starts from options().mu.
  void reset();
  // The velocity for the normal equations of `iteration`, evaluated by
  // stage `stage` (a new stage restarts adaptive damping).
  Vector6d step(const NormalEquations& ne, int iteration, int stage);
  // The damping the last step used.
  double mu() const { return mu_; }
  const ControlOptions& options() const { return options_; }

 private:
  ControlOptions options_;
  double mu_;
  double previous_error_ = 0;
  int previous_stage_ = -1;
};

}  // namespace histvs
