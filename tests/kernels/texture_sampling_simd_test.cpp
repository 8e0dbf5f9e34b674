// sampleTexturePixels and sampleTextureGrey (vectorised) against their
// scalar references, on every compiled target the CPU runs: within one grey
// level on targets with fused multiply-adds (and the same bytes on all of
// them), the reference's bytes on the others. The lines take the byte
// lookups (magnified, on one or two texture rows, from one load or two) and
// the gathers (rotated, minified, at the texture's right edge), with clamped
// coordinates, perspective, runs of every length around the vector widths,
// and textures too small for the vector passes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "histvs_kernels/simd.hpp"
#include "histvs_kernels/texture_sampling.hpp"
#include "kernel_test_support.hpp"

namespace histvs::kernels::test {
namespace {

struct TestTexture {
  int cols, rows;
  std::vector<std::uint8_t> texels;
  std::size_t step;

  TestTexture(int c, int r, std::uint32_t seed) : cols(c), rows(r), step(static_cast<std::size_t>(c) + 7) {
    // Rows are step apart; the padding bytes are texels too (the taps'
    // words read past a row's end into the next row or the padding).
    texels.resize(step * static_cast<std::size_t>(r) + 8);
    for (std::size_t i = 0; i < texels.size(); ++i) texels[i] = static_cast<std::uint8_t>(hash(seed * 7919U + static_cast<std::uint32_t>(i)));
  }
  TextureView view() const { return {texels.data(), step, cols, rows}; }
};

// tu = (a0 + a1 m) / D, tv = (b0 + b1 m) / D with D = d0 + d1 m: the
// plain affine map (u0 + du m, v0 + dv m) scaled by D, so that every line
// below is named by where it reads.
TextureLine line(double u0, double du, double v0, double dv, double d0, double d1, int first, int last) {
  // (u0 + du m) D = u0 d0 + (u0 d1 + du d0) m + du d1 m^2: affine only
  // with d1 = 0, so the perspective lines name their numerators directly.
  if (d1 != 0) return {u0, du, v0, dv, d0, d1, 2.5 * d0, first, last};
  return {u0 * d0, du * d0, v0 * d0, dv * d0, d0, 0.0, 2.5 * d0, first, last};
}

std::vector<TextureLine> lines(const TestTexture& t) {
  const double w = t.cols, h = t.rows;
  std::vector<TextureLine> out;
  for (int first : {0, 3, 5})
    for (int n : {0, 1, 3, 4, 5, 7, 8, 9, 12, 16, 17, 31, 64, 101}) {
      const int last = first + n;
      out.push_back(line(0.3, 0.37, 0.4 * h, 0.0, 1.0, 0.0, first, last));         // magnified, one row
      out.push_back(line(0.6, 0.41, 0.2 * h, 0.09, 1.0, 0.0, first, last));        // two rows in 8 samples
      out.push_back(line(0.2 * w, 0.3, 0.1 * h, 0.8, 1.0, 0.0, first, last));      // rotated: gathers
      out.push_back(line(0.4, 2.2, 0.5 * h, 0.0, 1.0, 0.0, first, last));          // two loads (8 lanes)
      out.push_back(line(0.1, 4.7, 0.5 * h, 0.01, 1.0, 0.0, first, last));         // two loads (4 lanes), gathers (8)
      out.push_back(line(w - 3.2, 0.05, 0.3 * h, 0.0, 1.0, 0.0, first, last));     // at the right edge
      out.push_back(line(-5.0, 0.9, -2.0, 0.3, 1.0, 0.0, first, last));            // clamped at the left and top
      out.push_back(line(w + 2.0, 0.5, h + 4.0, 0.2, 1.0, 0.0, first, last));      // clamped at the right and bottom
      out.push_back(line(0.7, 0.33, 0.45 * h, -0.02, -1.3, 0.0, first, last));     // D < 0
      out.push_back(line(1.1, 0.31, 0.6 * h, 0.004, 1.0, 0.002, first, last));     // perspective
    }
  return out;
}

std::vector<TestTexture> textures() {
  return {{2, 2, 1}, {3, 40, 2}, {37, 29, 3}, {64, 64, 4}, {300, 7, 5}, {1, 9, 6}, {9, 1, 7}};
}

constexpr std::uint8_t kSentinel = 0xa5;
constexpr float kDepthSentinel = -7.0f;
constexpr double kGreySentinel = -9.0;

struct Sampled {
  std::vector<float> depth;
  std::vector<std::uint8_t> image;
  std::vector<double> grey;
};

Sampled sample(const TestTexture& t, const TextureLine& l, bool simd) {
  const std::size_t n = static_cast<std::size_t>(l.last) + 4;
  Sampled s{std::vector<float>(n, kDepthSentinel), std::vector<std::uint8_t>(n, kSentinel),
            std::vector<double>(n, kGreySentinel)};
  if (simd) {
    sampleTexturePixels(t.view(), l, {s.depth.data(), s.image.data()});
    sampleTextureGrey(t.view(), l, s.grey.data());
  } else {
    sampleTexturePixelsScalar(t.view(), l, {s.depth.data(), s.image.data()});
    sampleTextureGreyScalar(t.view(), l, s.grey.data());
  }
  return s;
}

// AVX2 and the AVX-512 targets fuse multiply-adds; SSE4, SSSE3 and the
// scalar target round each product.
bool fuses(const SimdTarget& t) { return t.name.rfind("AVX", 0) == 0; }

class TextureSampling : public PerTarget {};

TEST_P(TextureSampling, MatchesTheScalarReference) {
  const bool fused = fuses(GetParam());
  long samples = 0, off_by_one = 0;
  for (const TestTexture& t : textures())
    for (const TextureLine& l : lines(t)) {
      const Sampled ref = sample(t, l, false), got = sample(t, l, true);
      const std::string where = std::to_string(t.cols) + "x" + std::to_string(t.rows) + " line at (" +
                                std::to_string(l.a0) + ", " + std::to_string(l.b0) + ") step (" + std::to_string(l.a1) +
                                ", " + std::to_string(l.b1) + ") m in [" + std::to_string(l.first) + ", " +
                                std::to_string(l.last) + ")";
      for (int m = 0; m < static_cast<int>(ref.image.size()); ++m) {
        const auto i = static_cast<std::size_t>(m);
        if (m < l.first || m >= l.last) {
          ASSERT_EQ(got.image[i], kSentinel) << where << ": wrote outside the run at " << m;
          ASSERT_EQ(got.depth[i], kDepthSentinel) << where << " at " << m;
          ASSERT_EQ(got.grey[i], kGreySentinel) << where << " at " << m;
          continue;
        }
        ++samples;
        if (fused) {
          ASSERT_LE(std::abs(got.image[i] - ref.image[i]), 1) << where << " at " << m;
          off_by_one += got.image[i] != ref.image[i];
          ASSERT_NEAR(got.depth[i], ref.depth[i], 2 * std::numeric_limits<float>::epsilon() * std::abs(ref.depth[i]))
              << where << " at " << m;
          ASSERT_NEAR(got.grey[i], ref.grey[i], 1e-9) << where << " at " << m;
        } else {
          ASSERT_EQ(got.image[i], ref.image[i]) << where << " at " << m;
          ASSERT_EQ(got.depth[i], ref.depth[i]) << where << " at " << m;
          ASSERT_EQ(got.grey[i], ref.grey[i]) << where << " at " << m;
        }
      }
    }
  EXPECT_GT(samples, 50000);
  // A fused product changes a rounded grey level only where the grey level
  // sits within about 1e-13 of a half: almost never.
  EXPECT_LT(off_by_one, samples / 1000);
}

INSTANTIATE_TEST_SUITE_P(AllTargets, TextureSampling, ::testing::ValuesIn(compiledTargets()), targetName);

// The targets that fuse give the same bytes as each other, so that which
// one a machine runs does not move a rendered image.
TEST(TextureSamplingTargets, TheFusingTargetsAgreeBitForBit) {
  std::vector<SimdTarget> fusing;
  for (const SimdTarget& t : compiledTargets())
    if (t.cpu_supported && fuses(t)) fusing.push_back(t);
  if (fusing.size() < 2) GTEST_SKIP() << "fewer than two fusing targets run on this CPU";
  struct Reset {
    ~Reset() { resetTarget(); }
  } reset;
  for (const TestTexture& t : textures())
    for (const TextureLine& l : lines(t)) {
      ASSERT_TRUE(forceTarget(fusing[0].id));
      const Sampled first = sample(t, l, true);
      for (std::size_t k = 1; k < fusing.size(); ++k) {
        ASSERT_TRUE(forceTarget(fusing[k].id));
        const Sampled other = sample(t, l, true);
        EXPECT_EQ(other.image, first.image) << fusing[k].name << " against " << fusing[0].name;
        EXPECT_EQ(other.depth, first.depth) << fusing[k].name << " against " << fusing[0].name;
        EXPECT_EQ(other.grey, first.grey) << fusing[k].name << " against " << fusing[0].name;
      }
    }
}

}  // namespace
}  // namespace histvs::kernels::test
