#include "histvs_kernels/depth_edges.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace histvs::kernels {

namespace {

// dst(u, v) = op over src(u - r .. u + r, v) from `identity`, the window cut
// at the image's left and right edges; dst is dense.
template <class Op>
void rowFilter(const float* src, std::ptrdiff_t stride, int width, int height, int r, Op op, float identity,
               float* dst) {
  for (int v = 0; v < height; ++v) {
    const float* s = src + static_cast<std::ptrdiff_t>(v) * stride;
    float* d = dst + static_cast<std::ptrdiff_t>(v) * width;
    for (int u = 0; u < width; ++u) {
      float m = identity;
      for (int k = std::max(0, u - r); k <= std::min(width - 1, u + r); ++k) m = op(m, s[k]);
      d[u] = m;
    }
  }
}

// op over column u of the dense `src` from `identity`, rows v - r .. v + r
// cut at the image's top and bottom.
template <class Op>
float columnAt(const float* src, int width, int height, int u, int v, int r, Op op, float identity) {
  float m = identity;
  for (int k = std::max(0, v - r); k <= std::min(height - 1, v + r); ++k)
    m = op(m, src[static_cast<std::ptrdiff_t>(k) * width + u]);
  return m;
}

constexpr float kInf = std::numeric_limits<float>::infinity();
const auto kMax = [](float a, float b) { return std::max(a, b); };
const auto kMin = [](float a, float b) { return std::min(a, b); };
// Holes (0) and empty pixels (+inf) never win: the largest measured depth.
const auto kMaxMeasured = [](float a, float b) { return b == kInf ? a : std::max(a, b); };

}  // namespace

std::size_t depthEdgesScratchFloats(int width, int height) {
  return width > 0 && height > 0 ? 2 * static_cast<std::size_t>(width) * static_cast<std::size_t>(height) : 0;
}

void prepareDepthScalar(const float* in, std::ptrdiff_t stride, int width, int height, const DepthEdgeParameters& p,
                        float* out, float* scratch) {
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  float* s1 = scratch;
  float* s2 = scratch + n;

  // docs/derivation.md [depth-holes].
  bool holes = false;
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const float z = in[static_cast<std::ptrdiff_t>(v) * stride + u];
      out[static_cast<std::size_t>(v) * width + u] = z;
      holes = holes || z == 0;
    }
  if (holes) {
    if (p.hole_radius > 0) rowFilter(in, stride, width, height, p.hole_radius, kMaxMeasured, 0.0f, s1);
    for (int v = 0; v < height; ++v)
      for (int u = 0; u < width; ++u) {
        float& z = out[static_cast<std::size_t>(v) * width + u];
        if (z != 0) continue;
        const float m = p.hole_radius > 0 ? columnAt(s1, width, height, u, v, p.hole_radius, kMaxMeasured, 0.0f) : 0.0f;
        z = m > 0 ? m : kInf;
      }
  }
  // docs/derivation.md [no-surface-depth].
  for (std::size_t i = 0; i < n; ++i)
    if (out[i] == kInf) out[i] = p.far_depth;

  // docs/derivation.md [edge-owner-rule].
  if (p.edge_radius <= 0) return;
  const int r = p.edge_radius;
  rowFilter(out, width, width, height, r, kMin, kInf, s1);
  rowFilter(out, width, width, height, r, kMax, 0.0f, s2);
  const auto ratio = static_cast<float>(p.edge_ratio);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const float lo = columnAt(s1, width, height, u, v, r, kMin, kInf);
      const float hi = columnAt(s2, width, height, u, v, r, kMax, 0.0f);
      if (hi > ratio * lo) out[static_cast<std::size_t>(v) * width + u] = lo;
    }
}

}  // namespace histvs::kernels
