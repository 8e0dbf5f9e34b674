// znccPass (vectorised) against znccPassScalar, on every compiled target the
// CPU runs: every tile's 66 sums, each held to the Cauchy-Schwarz bound of
// its magnitude (1e-5 relative), the counts and the integer sums exactly;
// saturated pixels are left out the same way.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "histvs_kernels/simd.hpp"
#include "histvs_kernels/zncc_pass.hpp"
#include "kernel_test_support.hpp"

namespace histvs::kernels::test {
namespace {

constexpr double kTolerance = 1e-5;

// The magnitude each sum is compared against: sqrt(sum a^2 sum b^2) for a
// sum of products a b, from the scalar sums.
double scale(const double* s, int index) {
  auto sq = [&](int i) { return std::sqrt(std::max(s[i], 1e-30)); };
  const double n = sq(kZnccCount), ii = sq(kZnccSumII), dd = sq(kZnccSumDD);
  const double uu = sq(kZnccSumUU), vv = sq(kZnccSumVV);
  auto ll = [&](int a) {
    int k = kZnccSumLL;
    for (int r = 0; r < a; ++r) k += 6 - r;
    return sq(k);
  };
  if (index == kZnccSumI) return n * ii;
  if (index == kZnccSumD) return n * dd;
  if (index == kZnccSumID) return ii * dd;
  if (index >= kZnccSumL && index < kZnccSumL + 6) return n * ll(index - kZnccSumL);
  if (index >= kZnccSumIL && index < kZnccSumIL + 6) return ii * ll(index - kZnccSumIL);
  if (index >= kZnccSumDL && index < kZnccSumDL + 6) return dd * ll(index - kZnccSumDL);
  if (index >= kZnccSumLL && index < kZnccSumU) {
    int k = kZnccSumLL;
    for (int a = 0; a < 6; ++a)
      for (int b = a; b < 6; ++b, ++k)
        if (k == index) return ll(a) * ll(b);
  }
  if (index == kZnccSumU) return n * uu;
  if (index == kZnccSumV) return n * vv;
  if (index == kZnccSumUV) return uu * vv;
  if (index == kZnccSumUI) return uu * ii;
  if (index == kZnccSumVI) return vv * ii;
  if (index == kZnccSumUD) return uu * dd;
  if (index == kZnccSumVD) return vv * dd;
  if (index >= kZnccSumUL && index < kZnccSumUL + 6) return uu * ll(index - kZnccSumUL);
  if (index >= kZnccSumVL && index < kZnccSumVL + 6) return vv * ll(index - kZnccSumVL);
  return std::abs(s[index]);  // N, sum I^2, sum D^2, sum u'^2, sum v'^2: themselves
}

struct Case {
  int width = 320, height = 240, tiles = 4;
  GradientFilter gradient = GradientFilter::visp7;
  bool from_desired = false, depth_map = false, plane = true;
  Texture texture = Texture::random;
};

void expectMatchesScalar(const Case& c) {
  std::ostringstream what;
  what << c.width << "x" << c.height << " tiles " << c.tiles << " filter " << static_cast<int>(c.gradient)
       << (c.from_desired ? " from-desired" : " from-current") << (c.depth_map ? " depth-map" : " constant-Z")
       << (c.plane ? " plane" : " mean");
  SCOPED_TRACE(what.str());
  const TestImage desired = makeImage(c.width, c.height, c.texture, 9);
  TestImage current = desired;
  // Shifted by a pixel, relit (some pixels saturate) and perturbed.
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u) {
      const int src = desired.pixels[static_cast<std::size_t>(v) * desired.stride + std::min(u + 1, c.width - 1)];
      const int noise = static_cast<int>(hash(static_cast<std::uint32_t>(v * 131 + u)) % 7) - 3;
      current.pixels[static_cast<std::size_t>(v) * current.stride + u] =
          static_cast<std::uint8_t>(std::clamp(src * 6 / 5 - 10 + noise, 0, 255));
    }
  const TestDepth depth = makeDepth(c.width, c.height, 5);
  const int border = gradientRadius(c.gradient) + 1;
  std::vector<Tile> tiles;
  for (int j = 0; j < c.tiles; ++j)
    for (int i = 0; i < c.tiles; ++i) {
      const int w = c.width - 2 * border, h = c.height - 2 * border;
      tiles.push_back({border + i * w / c.tiles, border + (i + 1) * w / c.tiles, border + j * h / c.tiles,
                       border + (j + 1) * h / c.tiles});
    }
  ZnccPassInput in;
  in.current = current.view();
  in.desired = desired.view();
  in.gradient_image = c.from_desired ? desired.view() : current.view();
  in.depth = c.depth_map ? depth.view() : Depth{nullptr, 0, 0.9};
  in.camera = cameraFor(c.width, c.height);
  in.gradient = c.gradient;
  in.tiles = tiles.data();
  in.tile_count = static_cast<int>(tiles.size());
  in.plane = c.plane;
  std::vector<double> expected(tiles.size() * kZnccSums), actual(expected.size(), -1.0);
  znccPassScalar(in, expected.data());
  znccPass(in, actual.data());
  for (std::size_t t = 0; t < tiles.size(); ++t) {
    const double* e = expected.data() + t * kZnccSums;
    const double* a = actual.data() + t * kZnccSums;
    EXPECT_EQ(a[kZnccCount], e[kZnccCount]) << "tile " << t;
    EXPECT_GT(e[kZnccCount], 0) << "tile " << t;
    for (int i : {kZnccSumI, kZnccSumII, kZnccSumD, kZnccSumDD, kZnccSumID})
      EXPECT_EQ(a[i], e[i]) << "tile " << t << " sum " << i;  // integers, exact in float
    for (int i = 0; i < kZnccSums; ++i) EXPECT_NEAR(a[i], e[i], kTolerance * scale(e, i)) << "tile " << t << " sum " << i;
  }
}

class ZnccSimd : public PerTarget {};

TEST_P(ZnccSimd, MatchesScalar) {
  int n = 0;
  for (auto [w, h, tiles] : {std::tuple{320, 240, 4}, std::tuple{97, 61, 3}, std::tuple{40, 30, 5}})
    for (GradientFilter f : {GradientFilter::central, GradientFilter::sobel, GradientFilter::visp7})
      for (bool from_desired : {false, true})
        for (bool depth_map : {false, true}) {
          Case c;
          c.width = w;
          c.height = h;
          c.tiles = tiles;
          c.gradient = f;
          c.from_desired = from_desired;
          c.depth_map = depth_map;
          c.plane = n % 2 == 0;
          c.texture = n % 3 == 0 ? Texture::smooth : Texture::random;
          ++n;
          expectMatchesScalar(c);
        }
}

TEST_P(ZnccSimd, SaturatedPixelsAreLeftOut) {
  TestImage img = makeImage(64, 48, Texture::random, 4);
  Tile tile{8, 56, 8, 40};
  ZnccPassInput in;
  in.current = img.view();
  in.desired = img.view();
  in.gradient_image = img.view();
  in.depth = {nullptr, 0, 1.0};
  in.camera = cameraFor(64, 48);
  in.tiles = &tile;
  in.tile_count = 1;
  long valid = 0;
  for (int v = tile.v_begin; v < tile.v_end; ++v)
    for (int u = tile.u_begin; u < tile.u_end; ++u) {
      const int g = img.pixels[static_cast<std::size_t>(v) * img.stride + u];
      valid += g >= 1 && g <= 254;
    }
  std::vector<double> s(kZnccSums);
  znccPass(in, s.data());
  EXPECT_EQ(s[kZnccCount], static_cast<double>(valid));
  EXPECT_LT(valid, 48 * 32);
}

INSTANTIATE_TEST_SUITE_P(Targets, ZnccSimd, ::testing::ValuesIn(compiledTargets()), targetName);

}  // namespace
}  // namespace histvs::kernels::test
