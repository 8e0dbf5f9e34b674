// photometricPass and the robust pair photometricErrorHistogram,
// robustPhotometricPass (vectorised) against their scalar references, on
// every compiled target the CPU runs; the robust scalar reference against
// the definition of lib/src/photometric_servo_feature.cpp.
//
// Criterion (for the robust pass too, with its weighted H and g), with H,
// g, s = sum e^2 from the scalar reference:
//   |dH_ab| <= 1e-5 sqrt(H_aa H_bb),  |dg_a| <= 1e-5 sqrt(H_aa s),
//   |ds| <= 1e-12 s, and the same pixel count,
// i.e. each entry relative to the Cauchy-Schwarz bound of its magnitude.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>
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

std::string describe(const Case& c) {
  std::ostringstream what;
  what << c.width << "x" << c.height << (c.texture == Texture::random ? " random" : " smooth")
       << " filter=" << static_cast<int>(c.gradient) << (c.from_desired ? " from-desired" : " from-current")
       << (c.depth_map ? " depth-map" : " constant-Z") << " border+" << c.extra_border;
  return what.str();
}

// A case's images and pass input; `occluded` pastes a flat patch over a
// fifth of the current image, so that the robust weights reject pixels.
struct Scene {
  TestImage desired, current;
  TestDepth depth;
  PhotometricPassInput in;

  Scene(const Case& c, bool occluded = false)
      : desired(makeImage(c.width, c.height, c.texture, 5)), current(desired), depth(makeDepth(c.width, c.height, 17)) {
    // The current image: the same texture, shifted by a pixel and perturbed.
    for (int v = 0; v < c.height; ++v)
      for (int u = 0; u < c.width; ++u) {
        const int src = desired.pixels[static_cast<std::size_t>(v) * desired.stride + std::min(u + 1, c.width - 1)];
        const int noise = static_cast<int>(hash(static_cast<std::uint32_t>(v * 131 + u)) % 9) - 4;
        const bool patch = occluded && u < c.width / 2 && v < 2 * c.height / 5;
        current.pixels[static_cast<std::size_t>(v) * current.stride + u] =
            static_cast<std::uint8_t>(patch ? 250 : std::clamp(src + noise, 0, 255));
      }
    in.current = current.view();
    in.desired = desired.view();
    in.depth = c.depth_map ? depth.view() : Depth{nullptr, 0, 0.9};
    in.camera = cameraFor(c.width, c.height);
    in.gradient = c.gradient;
    in.gradient_from_desired = c.from_desired;
    in.border = gradientRadius(c.gradient) + c.extra_border;
  }
};

// The criterion above.
void expectNear(const PhotometricNormalEquations& actual, const PhotometricNormalEquations& expected) {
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

void expectMatchesScalar(const Case& c) {
  SCOPED_TRACE(describe(c));
  const Scene scene(c);
  PhotometricNormalEquations expected, actual;
  photometricPassScalar(scene.in, &expected);
  std::vector<float> scratch(photometricScratchFloats(scene.in));
  photometricPass(scene.in, &actual, scratch.data());
  expectNear(actual, expected);
}

// Median and MAD as lib/src/photometric_servo_feature.cpp takes them:
// nth_element's element n / 2 of the errors, then of |e - median|.
TukeyScale nthElementScale(std::vector<double> e) {
  TukeyScale s;
  const std::size_t n = e.size();
  if (n == 0) return s;
  std::nth_element(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(n / 2), e.end());
  s.median = e[n / 2];
  for (double& x : e) x = std::abs(x - s.median);
  std::nth_element(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(n / 2), e.end());
  s.mad = e[n / 2];
  s.cut = 4.685 * std::max(1.4826 * s.mad, 1.0);
  return s;
}

// The robust normal equations from the materialised L and e, with the
// weights of lib/src/photometric_servo_feature.cpp.
PhotometricNormalEquations materialisedRobust(const PhotometricPassInput& in, TukeyScale* scale) {
  const std::size_t n = photometricPixelCount(in);
  std::vector<double> L(6 * n), e(n);
  photometricInteractionScalar(in, L.data(), e.data());
  *scale = nthElementScale(e);
  PhotometricNormalEquations ne;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = (e[i] - scale->median) / scale->cut;
    const double w = std::abs(r) < 1 ? (1 - r * r) * (1 - r * r) : 0.0;
    for (int a = 0; a < 6; ++a) {
      ne.g[a] += w * e[i] * L[6 * i + a];
      for (int b = 0; b < 6; ++b) ne.H[a * 6 + b] += w * L[6 * i + a] * L[6 * i + b];
    }
    ne.sum_squared_error += e[i] * e[i];
  }
  ne.pixel_count = static_cast<long>(n);
  return ne;
}

class PhotometricSimd : public PerTarget {};

// Every filter, both sources of the gradient and both depths on each size;
// texture and border cycle.
std::vector<Case> sweep(const std::vector<std::pair<int, int>>& sizes) {
  std::vector<Case> cases;
  int n = 0;
  for (const auto& [width, height] : sizes)
    for (GradientFilter f : {GradientFilter::central, GradientFilter::sobel, GradientFilter::visp7})
      for (bool from_desired : {true, false})
        for (bool depth_map : {false, true}) {
          Case c;
          c.width = width;
          c.height = height;
          c.gradient = f;
          c.from_desired = from_desired;
          c.depth_map = depth_map;
          c.texture = n % 2 == 0 ? Texture::random : Texture::smooth;
          c.extra_border = n % 3;
          ++n;
          cases.push_back(c);
        }
  return cases;
}

TEST_P(PhotometricSimd, MatchesScalar) {
  for (const Case& c : sweep({{37, 29}, {321, 241}, {320, 240}, {12, 9}})) expectMatchesScalar(c);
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

// Cases like MatchesScalar's, each on a clean and an occluded current image.
std::vector<std::pair<Case, bool>> robustCases() {
  std::vector<std::pair<Case, bool>> cases;
  for (const Case& c : sweep({{37, 29}, {321, 241}, {12, 9}, {7, 7}}))
    for (bool occluded : {false, true}) cases.push_back({c, occluded});
  return cases;
}

TEST_P(PhotometricSimd, ErrorHistogramMatchesScalarExactly) {
  for (const auto& [c, occluded] : robustCases()) {
    SCOPED_TRACE(describe(c) + (occluded ? " occluded" : ""));
    const Scene scene(c, occluded);
    PhotometricErrorHistogram expected, actual;
    photometricErrorHistogramScalar(scene.in, &expected);
    actual.count[3] = 99;
    photometricErrorHistogram(scene.in, &actual);
    EXPECT_EQ(actual.pixel_count, expected.pixel_count);
    EXPECT_EQ(expected.pixel_count, static_cast<long>(photometricPixelCount(scene.in)));
    EXPECT_TRUE(std::equal(actual.count, actual.count + kErrorLevels, expected.count));
  }
}

TEST_P(PhotometricSimd, RobustPassMatchesScalar) {
  for (const auto& [c, occluded] : robustCases()) {
    SCOPED_TRACE(describe(c) + (occluded ? " occluded" : ""));
    const Scene scene(c, occluded);
    PhotometricErrorHistogram h;
    photometricErrorHistogram(scene.in, &h);
    const TukeyScale scale = tukeyScale(h);
    PhotometricNormalEquations expected, actual;
    robustPhotometricPassScalar(scene.in, scale, &expected);
    std::vector<float> scratch(photometricScratchFloats(scene.in));
    robustPhotometricPass(scene.in, scale, &actual, scratch.data());
    expectNear(actual, expected);
  }
}

// Guesses around the image's own scale, and ones outside the errors' range
// (which the vectorised counts hand to the scalar reference).
TEST_P(PhotometricSimd, ScaleCountsMatchScalarExactly) {
  for (const auto& [c, occluded] : robustCases()) {
    SCOPED_TRACE(describe(c) + (occluded ? " occluded" : ""));
    const Scene scene(c, occluded);
    PhotometricErrorHistogram h;
    photometricErrorHistogramScalar(scene.in, &h);
    const TukeyScale scale = tukeyScale(h);
    const int m = static_cast<int>(scale.median), a = static_cast<int>(scale.mad);
    for (const auto& [median, mad] : {std::pair{m, a}, std::pair{m + 1, a}, std::pair{m - 1, a + 1},
                                      std::pair{m, a - 1}, std::pair{-255, 510}, std::pair{255, 0},
                                      std::pair{300, 2}, std::pair{m, 600}, std::pair{m, -1}}) {
      SCOPED_TRACE("guess " + std::to_string(median) + ", " + std::to_string(mad));
      TukeyScaleCounts expected, actual;
      photometricScaleCountsScalar(scene.in, median, mad, &expected);
      actual.below_mad = 99;
      photometricScaleCounts(scene.in, median, mad, &actual);
      EXPECT_EQ(actual.median, median);
      EXPECT_EQ(actual.mad, mad);
      EXPECT_EQ(actual.below_median, expected.below_median);
      EXPECT_EQ(actual.up_to_median, expected.up_to_median);
      EXPECT_EQ(actual.below_mad, expected.below_mad);
      EXPECT_EQ(actual.up_to_mad, expected.up_to_mad);
      EXPECT_EQ(actual.pixel_count, expected.pixel_count);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Targets, PhotometricSimd, ::testing::ValuesIn(compiledTargets()), targetName);

// The histogram's median and MAD are nth_element's, and the scalar robust
// pass is the materialised computation of lib/src/photometric_servo_feature.cpp.
TEST(RobustPhotometric, ScalarReferenceIsTheMaterialisedDefinition) {
  for (const auto& [c, occluded] : robustCases()) {
    SCOPED_TRACE(describe(c) + (occluded ? " occluded" : ""));
    const Scene scene(c, occluded);
    TukeyScale want;
    const PhotometricNormalEquations expected = materialisedRobust(scene.in, &want);
    PhotometricErrorHistogram h;
    photometricErrorHistogramScalar(scene.in, &h);
    const TukeyScale got = tukeyScale(h);
    EXPECT_EQ(got.median, want.median);
    EXPECT_EQ(got.mad, want.mad);
    EXPECT_EQ(got.cut, want.cut);
    PhotometricNormalEquations actual, plain;
    robustPhotometricPassScalar(scene.in, got, &actual);
    photometricPassScalar(scene.in, &plain);
    // The occluder lowers some weights below one (where it meets the interior).
    if (occluded && c.width >= 37) {
      EXPECT_LT(actual.H[0], plain.H[0]);
    }
    EXPECT_EQ(actual.pixel_count, expected.pixel_count);
    EXPECT_NEAR(actual.sum_squared_error, expected.sum_squared_error, 1e-12 * expected.sum_squared_error);
    for (int a = 0; a < 6; ++a) {
      for (int b = 0; b < 6; ++b)
        EXPECT_NEAR(actual.H[a * 6 + b], expected.H[a * 6 + b],
                    1e-12 * std::sqrt(expected.H[a * 6 + a] * expected.H[b * 6 + b]) + 1e-300);
      EXPECT_NEAR(actual.g[a], expected.g[a], 1e-12 * std::sqrt(expected.H[a * 6 + a] * expected.sum_squared_error) + 1e-300);
    }
  }
}

// Hand-made error lists: odd and even counts, ties, the extremes of the
// range, one error, none.
const std::vector<std::vector<int>> kErrorLists = {{},
                                                   {0},
                                                   {-255},
                                                   {255, -255},
                                                   {3, 3, 3, 3},
                                                   {1, 2},
                                                   {-5, 7, 7, 100, -255, 255, 0},
                                                   {0, 0, 0, 1, 1, 200, 200, 200},
                                                   {-1, -1, 4, 4, 4, 9, -30, -30, 250, 251}};

// Their histograms, each against nth_element on the listed errors.
TEST(RobustPhotometric, TukeyScaleIsNthElementsMedianAndMad) {
  for (const std::vector<int>& errors : kErrorLists) {
    PhotometricErrorHistogram h;
    for (int e : errors) ++h.count[e + 255];
    h.pixel_count = static_cast<long>(errors.size());
    const TukeyScale got = tukeyScale(h);
    const TukeyScale want = nthElementScale(std::vector<double>(errors.begin(), errors.end()));
    EXPECT_EQ(got.median, want.median) << errors.size() << " errors";
    EXPECT_EQ(got.mad, want.mad) << errors.size() << " errors";
    EXPECT_EQ(got.cut, want.cut) << errors.size() << " errors";
  }
}

// The counts' check accepts the histogram's median and MAD and nothing
// else: every guess within 3 of them, on the hand-made error lists and on
// images.
TEST(RobustPhotometric, ScaleHoldsForTheHistogramsScaleAlone) {
  // No pixels have no median: then nothing holds.
  auto check = [](const PhotometricPassInput& in, const TukeyScale& scale) {
    const bool any = photometricPixelCount(in) > 0;
    const int m = static_cast<int>(scale.median), a = static_cast<int>(scale.mad);
    int held = 0;
    for (int median = m - 3; median <= m + 3; ++median)
      for (int mad = std::max(0, a - 3); mad <= a + 3; ++mad) {
        TukeyScaleCounts counts;
        photometricScaleCountsScalar(in, median, mad, &counts);
        const bool holds = scaleHolds(counts);
        EXPECT_EQ(holds, any && median == m && mad == a) << "guess " << median << ", " << mad;
        held += holds;
        if (holds) {
          const TukeyScale s = tukeyScale(median, mad);
          EXPECT_EQ(s.cut, scale.cut);
        }
      }
    return held;
  };
  for (const std::vector<int>& errors : kErrorLists) {
    SCOPED_TRACE(std::to_string(errors.size()) + " errors");
    // One row of pixels whose errors are the list: desired 255, current 255 + e
    // where e <= 0, desired 0 and current e otherwise.
    const int n = static_cast<int>(errors.size());
    std::vector<std::uint8_t> current(static_cast<std::size_t>(std::max(n, 1))), desired(current.size());
    for (int i = 0; i < n; ++i) {
      desired[i] = static_cast<std::uint8_t>(errors[i] <= 0 ? 255 : 0);
      current[i] = static_cast<std::uint8_t>(errors[i] <= 0 ? 255 + errors[i] : errors[i]);
    }
    PhotometricPassInput in;
    in.current = {current.data(), n, 1, std::max(n, 1)};
    in.desired = {desired.data(), n, 1, std::max(n, 1)};
    in.border = 0;
    PhotometricErrorHistogram h;
    photometricErrorHistogramScalar(in, &h);
    const int held = check(in, tukeyScale(h));
    EXPECT_EQ(held, n > 0 ? 1 : 0);
  }
  for (const auto& [c, occluded] : robustCases()) {
    SCOPED_TRACE(describe(c) + (occluded ? " occluded" : ""));
    const Scene scene(c, occluded);
    PhotometricErrorHistogram h;
    photometricErrorHistogramScalar(scene.in, &h);
    EXPECT_EQ(check(scene.in, tukeyScale(h)), h.pixel_count > 0 ? 1 : 0);
  }
}

// Strips of one image: their histograms add up to the whole image's.
TEST(RobustPhotometric, StripHistogramsAddUp) {
  Case c;
  c.width = 64;
  c.height = 40;
  const Scene scene(c, true);
  PhotometricErrorHistogram whole, sum;
  photometricErrorHistogramScalar(scene.in, &whole);
  const int b = scene.in.border, rows = c.height - 2 * b;
  for (int s = 0; s < 3; ++s) {
    const int top = b + rows * s / 3 - b, bottom = b + rows * (s + 1) / 3 + b;
    PhotometricPassInput strip = scene.in;
    strip.current.data += top * strip.current.stride;
    strip.desired.data += top * strip.desired.stride;
    strip.current.height = strip.desired.height = bottom - top;
    PhotometricErrorHistogram part;
    photometricErrorHistogram(strip, &part);
    addErrorHistogram(part, &sum);
  }
  EXPECT_EQ(sum.pixel_count, whole.pixel_count);
  EXPECT_TRUE(std::equal(sum.count, sum.count + kErrorLevels, whole.count));
}

}  // namespace
}  // namespace histvs::kernels::test
