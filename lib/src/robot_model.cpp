#include "histvs/robot_model.hpp"

#include <cmath>

#include "histvs/error.hpp"

namespace histvs {

void RobotModel::validate() const {
  if (!(std::isfinite(period_s) && period_s > 0))
    detail::fail("The robot's control period must be finite and positive, got ", period_s, " s.");
  if (!(std::isfinite(delay_frames) && delay_frames >= 0 && delay_frames <= 16))
    detail::fail("The robot's delay must be in [0, 16] frames, got ", delay_frames, ".");
  limits.validate();
}

}  // namespace histvs
