#include "histvs_sim/plant/calibration_error.hpp"

#include <cmath>

#include "histvs/error.hpp"

namespace histvs::sim {

void CalibrationError::validate() const {
  if (!(std::isfinite(focal) && focal > -0.5 && focal < 0.5))
    detail::fail("The focal-length error must be in (-0.5, 0.5) (a fraction), got ", focal, ".");
  if (!(std::isfinite(u0_px) && std::isfinite(v0_px) && std::abs(u0_px) <= 1000 && std::abs(v0_px) <= 1000))
    detail::fail("The principal-point error must be finite and at most 1000 px, got ", u0_px, ", ", v0_px, ".");
  if (!(std::isfinite(depth) && depth > -0.9 && depth < 10))
    detail::fail("The depth error must be in (-0.9, 10) (a fraction), got ", depth, ".");
}

CameraParameters CalibrationError::believedCamera(const CameraParameters& t) const {
  return {t.px * (1 + focal), t.py * (1 + focal), t.u0 + u0_px, t.v0 + v0_px};
}

}  // namespace histvs::sim
