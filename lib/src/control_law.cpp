#include "histvs/control_law.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "histvs/error.hpp"

namespace histvs {

std::string toString(ControlLaw law) { return law == ControlLaw::gauss_newton ? "gauss-newton" : "levenberg-marquardt"; }

void ControlOptions::validate() const {
  if (!(std::isfinite(lambda) && lambda > 0)) detail::fail("Gain lambda must be finite and positive, got ", lambda, ".");
  if (!(std::isfinite(mu) && mu >= 0)) detail::fail("LM damping mu must be finite and non-negative, got ", mu, ".");
  if (!(std::isfinite(mu_final) && mu_final >= 0))
    detail::fail("LM damping mu_final must be finite and non-negative, got ", mu_final, ".");
  if (adaptive_mu) {
    if (!(std::isfinite(mu_min) && mu_min >= 0 && std::isfinite(mu_max) && mu_max >= mu_min))
      detail::fail("Adaptive damping needs 0 <= mu_min <= mu_max, got ", mu_min, " and ", mu_max, ".");
    if (!(mu_decrease > 0 && mu_decrease <= 1)) detail::fail("mu_decrease must be in (0, 1], got ", mu_decrease, ".");
    if (!(mu_increase >= 1 && std::isfinite(mu_increase)))
      detail::fail("mu_increase must be finite and at least 1, got ", mu_increase, ".");
  }
}

Vector6d velocity(const Matrix6d& H, const Vector6d& g, const ControlOptions& o, int iteration) {
  if (!H.allFinite() || !g.allFinite()) detail::fail("The normal equations are not finite (NaN or infinity in H or g).");
  if (o.law == ControlLaw::gauss_newton) {
    // H^+ g equals L^+ e: both are the minimum-norm least-squares step.
    return -o.lambda * H.completeOrthogonalDecomposition().solve(g);
  }
  Matrix6d A = H;
  A.diagonal() += o.muAt(iteration) * H.diagonal();
  return -o.lambda * A.completeOrthogonalDecomposition().solve(g);
}

}  // namespace histvs
