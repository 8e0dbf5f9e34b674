#include "histvs/depth_registration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "histvs/depth_mode.hpp"
#include "histvs/error.hpp"

namespace histvs {

namespace {

// A point covers the pixel centres within this distance along each axis: a
// pixel's own half-width and a margin, so that a surface the move magnifies
// up to 1.5 times has no cracks, while a move of none puts each point on its
// own pixel alone.
constexpr double kReach = 0.75;

}  // namespace

void registerDepthMap(const DepthView& depth, const CameraParameters& dc, const Pose& colour_M_depth,
                      const CameraParameters& cc, int width, int height, std::vector<float>& out) {
  if (depth.empty()) detail::fail("The depth map to register is empty.");
  dc.validate();
  cc.validate();
  if (width < 1 || height < 1) detail::fail("The colour image size must be positive, got ", width, " x ", height, ".");
  if (!colour_M_depth.matrix().allFinite())
    detail::fail("The depth camera's pose in the colour camera's frame must be finite.");
  checkDepthMap(depth);
  constexpr float kUnset = std::numeric_limits<float>::infinity();
  out.assign(static_cast<std::size_t>(width) * height, kUnset);
  const Eigen::Matrix3d R = colour_M_depth.linear();
  const Eigen::Vector3d t = colour_M_depth.translation();
  for (int v = 0; v < depth.height; ++v)
    for (int u = 0; u < depth.width; ++u) {
      const double z = depth(u, v);
      if (!(z > 0 && std::isfinite(z))) continue;
      const Eigen::Vector3d X = R * Eigen::Vector3d((u - dc.u0) / dc.px * z, (v - dc.v0) / dc.py * z, z) + t;
      if (!(X.z() > 0)) continue;
      const double uc = cc.u0 + cc.px * X.x() / X.z(), vc = cc.v0 + cc.py * X.y() / X.z();
      if (!(uc > -kReach && uc < width - 1 + kReach && vc > -kReach && vc < height - 1 + kReach)) continue;
      const auto zc = static_cast<float>(X.z());
      const int x0 = std::max(0, static_cast<int>(std::ceil(uc - kReach)));
      const int x1 = std::min(width - 1, static_cast<int>(std::floor(uc + kReach)));
      const int y0 = std::max(0, static_cast<int>(std::ceil(vc - kReach)));
      const int y1 = std::min(height - 1, static_cast<int>(std::floor(vc + kReach)));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) {
          float& o = out[static_cast<std::size_t>(y) * width + x];
          if (zc < o) o = zc;
        }
    }
  for (float& o : out)
    if (o == kUnset) o = 0.0f;
}

}  // namespace histvs
