#include "histvs/prepared_depth.hpp"

#include <algorithm>
#include <cmath>

#include "histvs/error.hpp"
#include "histvs_kernels/depth_edges.hpp"

namespace histvs {

void DepthEdgeOptions::validate() const {
  if (edge_radius < 0 || edge_radius > 16)
    detail::fail("The depth edge radius must be in 0..16 pixels, got ", edge_radius, ".");
  if (desired_edge_radius < 0 || desired_edge_radius > 16)
    detail::fail("The desired depth's edge radius must be in 0..16 pixels, got ", desired_edge_radius, ".");
  if (!(std::isfinite(edge_ratio) && edge_ratio > 1))
    detail::fail("The depth edge ratio must be finite and above 1, got ", edge_ratio, ".");
  if (hole_radius < 0 || hole_radius > 256)
    detail::fail("The depth hole radius must be in 0..256 pixels, got ", hole_radius, ".");
}

DepthEdgeOptions widenedToReach(DepthEdgeOptions o, int reach) {
  for (int* r : {&o.edge_radius, &o.desired_edge_radius})
    if (*r > 0) *r = std::max(*r, reach);
  return o;
}

void checkDepthMap(const DepthView& d) {
  for (int v = 0; v < d.height; ++v)
    for (int u = 0; u < d.width; ++u) {
      const float z = d(u, v);
      if (std::isnan(z) || z < 0)
        detail::fail("Depth at pixel (", u, ", ", v, ") is ", z,
                     "; a depth must be positive metres, 0 (not measured) or +inf (nothing there).");
    }
}

PreparedDepthView PreparedDepthView::copyTo(std::vector<float>& buffer) const {
  if (empty()) return {};
  const DepthView& d = view_;
  buffer.resize(static_cast<std::size_t>(d.width) * d.height);
  for (int v = 0; v < d.height; ++v)
    std::copy(d.data + static_cast<std::ptrdiff_t>(v) * d.stride, d.data + static_cast<std::ptrdiff_t>(v) * d.stride + d.width,
              buffer.begin() + static_cast<std::ptrdiff_t>(v) * d.width);
  return PreparedDepthView(DepthView(buffer.data(), d.width, d.height));
}

PreparedDepthView prepareDepthMap(const DepthView& d, const DepthEdgeOptions& o, int edge_radius,
                                  std::vector<float>& out, std::vector<float>& scratch) {
  if (d.empty()) detail::fail("The depth map is empty.");
  checkDepthMap(d);
  kernels::DepthEdgeParameters p;
  p.edge_radius = edge_radius;
  p.edge_ratio = o.edge_ratio;
  p.hole_radius = o.hole_radius;
  out.resize(static_cast<std::size_t>(d.width) * d.height);
  scratch.resize(kernels::depthEdgesScratchFloats(d.width, d.height));
  kernels::prepareDepthScalar(d.data, d.stride, d.width, d.height, p, out.data(), scratch.data());
  return PreparedDepthView(DepthView(out.data(), d.width, d.height));
}

}  // namespace histvs
