#include "histvs/control_law.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "histvs/error.hpp"
#include "option_fields.hpp"

namespace histvs {

void ControlOptions::validate() const {
  fields::checkRanges(*this);
  if (adaptive_mu && mu_max < mu_min)
    detail::fail("Adaptive damping needs mu_min <= mu_max, got ", mu_min, " and ", mu_max, ".");
}

Vector6d velocity(const Matrix6d& H, const Vector6d& g, ControlLaw law, double lambda, double mu) {
  if (!H.allFinite() || !g.allFinite()) detail::fail("The normal equations are not finite (NaN or infinity in H or g).");
  if (law == ControlLaw::gauss_newton) {
    // H^+ g equals L^+ e: both are the minimum-norm least-squares step.
    return -lambda * H.completeOrthogonalDecomposition().solve(g);
  }
  Matrix6d A = H;
  A.diagonal() += mu * H.diagonal();
  return -lambda * A.completeOrthogonalDecomposition().solve(g);
}

Vector6d velocity(const Matrix6d& H, const Vector6d& g, const ControlOptions& o, int iteration) {
  return velocity(H, g, o.law, o.lambda, o.muAt(iteration));
}

VelocityLaw::VelocityLaw(const ControlOptions& options) : options_((options.validate(), options)), mu_(options.mu) {}

void VelocityLaw::reset() {
  mu_ = options_.mu;
  previous_error_ = 0;
  previous_stage_ = -1;
}

Vector6d VelocityLaw::step(const NormalEquations& ne, int iteration, int stage) {
  if (options_.adaptive_mu) {
    // A new stage brings a new error scale: start its damping afresh.
    if (stage != previous_stage_)
      mu_ = options_.mu;
    else
      mu_ = ne.feature_error < previous_error_ ? std::max(options_.mu_min, mu_ * options_.mu_decrease)
                                               : std::min(options_.mu_max, mu_ * options_.mu_increase);
    previous_error_ = ne.feature_error;
    previous_stage_ = stage;
  } else {
    mu_ = options_.muAt(iteration);
  }
  return velocity(ne.H, ne.g, options_.law, options_.lambda, mu_);
}

}  // namespace histvs
