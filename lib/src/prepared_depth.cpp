#include "histvs/prepared_depth.hpp"

#include <algorithm>
#include <cmath>

#include "histvs/error.hpp"
#include "histvs_kernels/depth_edges.hpp"
#include "option_fields.hpp"

namespace histvs {

void DepthEdgeOptions::validate() const { fields::checkRanges(*this); }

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
