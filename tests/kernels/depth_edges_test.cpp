// prepareDepthScalar against the rule written out pixel by pixel
// (docs/derivation.md [depth-holes], [no-surface-depth], [edge-owner-rule]),
// and the cases the rule exists for. The kernel is scalar only: one pass of
// a few comparisons per pixel, small beside the passes it feeds.
#include "histvs_kernels/depth_edges.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "kernel_test_support.hpp"

namespace histvs::kernels::test {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

struct Map {
  int width = 0, height = 0;
  std::ptrdiff_t stride = 0;
  std::vector<float> z;
  float& at(int u, int v) { return z[static_cast<std::size_t>(v) * stride + u]; }
  float at(int u, int v) const { return z[static_cast<std::size_t>(v) * stride + u]; }
};

Map makeMap(int width, int height, float value) {
  Map m{width, height, width + 3, {}};
  m.z.assign(static_cast<std::size_t>(m.stride) * height, value);
  return m;
}

std::vector<float> prepare(const Map& m, const DepthEdgeParameters& p) {
  std::vector<float> out(static_cast<std::size_t>(m.width) * m.height);
  std::vector<float> scratch(depthEdgesScratchFloats(m.width, m.height));
  prepareDepthScalar(m.z.data(), m.stride, m.width, m.height, p, out.data(), scratch.data());
  return out;
}

// The three steps, each over the square neighbourhood cut at the borders.
std::vector<float> reference(const Map& m, const DepthEdgeParameters& p) {
  const int w = m.width, h = m.height;
  auto neighbourhood = [&](int u, int v, int r, auto&& visit) {
    for (int vv = std::max(0, v - r); vv <= std::min(h - 1, v + r); ++vv)
      for (int uu = std::max(0, u - r); uu <= std::min(w - 1, u + r); ++uu) visit(uu, vv);
  };
  std::vector<float> filled(static_cast<std::size_t>(w) * h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      float z = m.at(u, v);
      if (z == 0) {
        float best = 0;
        neighbourhood(u, v, p.hole_radius, [&](int uu, int vv) {
          if (!std::isinf(m.at(uu, vv))) best = std::max(best, m.at(uu, vv));
        });
        z = best > 0 ? best : kInf;
      }
      filled[static_cast<std::size_t>(v) * w + u] = std::isinf(z) ? p.far_depth : z;
    }
  if (p.edge_radius == 0) return filled;
  std::vector<float> out = filled;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      float lo = kInf, hi = 0;
      neighbourhood(u, v, p.edge_radius, [&](int uu, int vv) {
        lo = std::min(lo, filled[static_cast<std::size_t>(vv) * w + uu]);
        hi = std::max(hi, filled[static_cast<std::size_t>(vv) * w + uu]);
      });
      if (hi > static_cast<float>(p.edge_ratio) * lo) out[static_cast<std::size_t>(v) * w + u] = lo;
    }
  return out;
}

// A slanted plane, a box in front of it, holes, and a patch of nothing.
Map scene(int width, int height) {
  Map m = makeMap(width, height, 0);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      float z = 1.0f + 0.002f * static_cast<float>(u) + 0.001f * static_cast<float>(v);
      if (u > width / 4 && u < width / 2 && v > height / 3 && v < 2 * height / 3) z = 0.4f;
      if (u > 3 * width / 4 && v < height / 4) z = kInf;
      const std::uint32_t r = hash(static_cast<std::uint32_t>(v * 977 + u));
      if (r % 53 == 0) z = 0;
      m.at(u, v) = z;
    }
  // A hole too large to be filled from its surroundings.
  for (int v = height - 30; v < height; ++v)
    for (int u = 0; u < 30; ++u) m.at(u, v) = 0;
  return m;
}

TEST(DepthEdges, MatchesTheRuleWrittenOutPixelByPixel) {
  for (int radius : {0, 1, 2, 4})
    for (int holes : {0, 3, 8}) {
      SCOPED_TRACE(::testing::Message() << "edge radius " << radius << ", hole radius " << holes);
      DepthEdgeParameters p;
      p.edge_radius = radius;
      p.hole_radius = holes;
      const Map m = scene(97, 61);
      const std::vector<float> out = prepare(m, p), ref = reference(m, p);
      ASSERT_EQ(out.size(), ref.size());
      for (std::size_t i = 0; i < out.size(); ++i) {
        ASSERT_EQ(out[i], ref[i]) << "pixel " << i % 97 << ", " << i / 97;
        ASSERT_TRUE(std::isfinite(out[i]) && out[i] > 0);
      }
    }
}

// Neighbouring depths within 5%: at most 1.5% across a 3 x 3 neighbourhood here.
TEST(DepthEdges, SmoothSurfacesAreLeftAlone) {
  Map m = makeMap(64, 48, 0);
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 64; ++u) m.at(u, v) = 0.8f + 0.1f * std::sin(0.05f * static_cast<float>(u + 2 * v));
  const std::vector<float> out = prepare(m, {});
  for (int v = 0; v < 48; ++v)
    for (int u = 0; u < 64; ++u) EXPECT_EQ(out[static_cast<std::size_t>(v) * 64 + u], m.at(u, v));
}

TEST(DepthEdgesOcclusion, TheNearDepthCoversTheFarPixelsNextToTheEdge) {
  // Near surface at u < 20, far at u >= 20, then nothing at u >= 40.
  Map m = makeMap(60, 10, 0.5f);
  for (int v = 0; v < 10; ++v)
    for (int u = 20; u < 60; ++u) m.at(u, v) = u < 40 ? 1.5f : kInf;
  DepthEdgeParameters p;
  p.edge_radius = 2;
  const std::vector<float> out = prepare(m, p);
  const float* row = out.data() + 5 * 60;
  for (int u = 0; u < 22; ++u) EXPECT_EQ(row[u], 0.5f) << u;  // the near side, and 2 far pixels
  for (int u = 22; u < 38; ++u) EXPECT_EQ(row[u], 1.5f) << u;
  for (int u = 38; u < 42; ++u) EXPECT_EQ(row[u], 1.5f) << u;  // far surface before nothing
  for (int u = 42; u < 60; ++u) EXPECT_EQ(row[u], p.far_depth) << u;
}

TEST(DepthEdgesHoles, AHoleTakesTheFarthestDepthAroundItOrElseIsEmpty) {
  // A projector shadow beside an edge: the hole lies on the far surface.
  Map m = makeMap(40, 10, 0.5f);
  for (int v = 0; v < 10; ++v) {
    for (int u = 20; u < 40; ++u) m.at(u, v) = 2.0f;
    for (int u = 20; u < 24; ++u) m.at(u, v) = 0;
  }
  DepthEdgeParameters p;
  p.edge_radius = 0;
  p.hole_radius = 5;  // every pixel of the 4-pixel hole sees the far surface
  std::vector<float> out = prepare(m, p);
  for (int u = 20; u < 24; ++u) EXPECT_EQ(out[5 * 40 + u], 2.0f) << u;
  // All holes: nothing measured anywhere.
  const Map empty = makeMap(8, 8, 0);
  out = prepare(empty, p);
  for (float z : out) EXPECT_EQ(z, p.far_depth);
}

}  // namespace
}  // namespace histvs::kernels::test
