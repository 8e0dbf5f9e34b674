// photometricPass (vectorised) against photometricPassScalar, on every
// compiled target the CPU runs.
//
// Criterion, with H, g, s = sum e^2 from the scalar reference:
//   |dH_ab| <= 1e-5 sqrt(H_aa H_bb),  |dg_a| <= 1e-5 sqrt(H_aa s),
//   |ds| <= 1e-12 s, and the same pixel count,
// i.e. each entry relative to the Cauchy-Schwarz bound of its magnitude.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <vector>

#include "histvs_kernels/photometric_pass.hpp"
#include "histvs_kernels/simd.hpp"
#include "kernel_test_support.hpp"

namespace histvs::kernels::test {
namespace {

constexpr double kTolerance = 1e-5;

struct Case {
  int width = 320, height = 240;
  Texture texture = Texture::random;
  GradientFilter gradient = GradientFilter::central;
  bool from_desired = true;
  bool depth_map = false;
  int extra_border = 0;
};

void expectMatchesScalar(const Case& c) {
  std::ostringstream what;
  what << c.width << "x" << c.height << (c.texture == Texture::random ? " random" : " smooth")
       << " filter=" << static_cast<int>(c.gradient) << (c.from_desired ? " from-desired" : " from-current")
       << (c.depth_map ? " depth-map" : " constant-Z") << " border+" << c.extra_border;
  SCOPED_TRACE(what.str());
  const TestImage desired = makeImage(c.width, c.height, c.texture, 5);
  // The current image: the same texture, shifted by a pixel and perturbed.
  TestImage current = desired;
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u) {
      const int src = desired.pixels[static_cast<std::size_t>(v) * desired.stride + std::min(u + 1, c.width - 1)];
      const int noise = static_cast<int>(hash(static_cast<std::uint32_t>(v * 131 + u)) % 9) - 4;
      current.pixels[static_cast<std::size_t>(v) * current.stride + u] =
          static_cast<std::uint8_t>(std::clamp(src + noise, 0, 255));
    }
  const TestDepth depth = makeDepth(c.width, c.height, 17);

  PhotometricPassInput in;
  in.current = current.view();
  in.desired = desired.view();
  in.depth = c.depth_map ? depth.view() : Depth{nullptr, 0, 0.9};
  in.camera = cameraFor(c.width, c.height);
  in.gradient = c.gradient;
  in.gradient_from_desired = c.from_desired;
  in.border = gradientRadius(c.gradient) + c.extra_border;

  PhotometricNormalEquations expected, actual;
  photometricPassScalar(in, &expected);
  std::vector<float> scratch(photometricScratchFloats(in));
  photometricPass(in, &actual, scratch.data());

  EXPECT_EQ(actual.pixel_count, expected.pixel_count);
  EXPECT_NEAR(actual.sum_squared_error, expected.sum_squared_error, 1e-12 * expected.sum_squared_error);
  for (int a = 0; a < 6; ++a) {
    for (int b = 0; b < 6; ++b)
      EXPECT_NEAR(actual.H[a * 6 + b], expected.H[a * 6 + b],
                  kTolerance * std::sqrt(expected.H[a * 6 + a] * expected.H[b * 6 + b]))
          << "H(" << a << ", " << b << ")";
    EXPECT_NEAR(actual.g[a], expected.g[a], kTolerance * std::sqrt(expected.H[a * 6 + a] * expected.sum_squared_error))
        << "g(" << a << ")";
  }
}

class PhotometricSimd : public PerTarget {};

TEST_P(PhotometricSimd, MatchesScalar) {
  const int sizes[][2] = {{37, 29}, {321, 241}, {320, 240}, {12, 9}};
  int n = 0;
  for (const auto& size : sizes)
    for (GradientFilter f : {GradientFilter::central, GradientFilter::sobel, GradientFilter::visp7})
      for (bool from_desired : {true, false})
        for (bool depth_map : {false, true}) {
          Case c;
          c.width = size[0];
          c.height = size[1];
          c.gradient = f;
          c.from_desired = from_desired;
          c.depth_map = depth_map;
          c.texture = n % 2 == 0 ? Texture::random : Texture::smooth;
          c.extra_border = n % 3 == 0 ? 0 : n % 3 == 1 ? 1 : 2;
          ++n;
          expectMatchesScalar(c);
        }
}

TEST_P(PhotometricSimd, EmptyInteriorGivesZero) {
  const TestImage img = makeImage(6, 6, Texture::random, 1);
  PhotometricPassInput in;
  in.current = img.view();
  in.desired = img.view();
  in.camera = cameraFor(6, 6);
  in.gradient = GradientFilter::visp7;
  in.border = 3;
  PhotometricNormalEquations out;
  out.pixel_count = 99;
  photometricPass(in, &out, nullptr);
  EXPECT_EQ(out.pixel_count, 0);
  EXPECT_EQ(out.sum_squared_error, 0.0);
}

INSTANTIATE_TEST_SUITE_P(Targets, PhotometricSimd, ::testing::ValuesIn(compiledTargets()), targetName);

}  // namespace
}  // namespace histvs::kernels::test
