// chromaticity (vectorised) against chromaticityScalar, on every compiled
// target the CPU runs: the same bytes for rg and hue-saturation, on random
// and smooth images of any width (partial steps included), on every
// colour of a coarse RGB lattice (ties between channels, black, greys), and
// the planes' defining values at a few known colours.
#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "histvs_kernels/chromaticity.hpp"
#include "histvs_kernels/simd.hpp"
#include "kernel_test_support.hpp"

namespace histvs::kernels::test {
namespace {

struct Planes {
  TestImage r, g, b;
  ColourImage view() const { return {r.pixels.data(), g.pixels.data(), b.pixels.data(), r.width, r.height, r.stride}; }
};

Planes makePlanes(int width, int height, Texture texture, std::uint32_t seed) {
  return {makeImage(width, height, texture, seed), makeImage(width, height, texture, seed + 1),
          makeImage(width, height, texture, seed + 2)};
}

struct Output {
  std::ptrdiff_t stride;
  std::vector<std::uint8_t> first, second;
  Output(int width, int height)
      : stride(width + 3),
        first(static_cast<std::size_t>(stride) * height, 7),
        second(static_cast<std::size_t>(stride) * height, 7) {}
};

void expectSame(const ColourImage& in, ChromaticitySpace space) {
  Output a(in.width, in.height), b(in.width, in.height);
  chromaticityScalar(in, space, a.first.data(), a.second.data(), a.stride);
  chromaticity(in, space, b.first.data(), b.second.data(), b.stride);
  EXPECT_EQ(a.first, b.first) << in.width << " x " << in.height << " space " << static_cast<int>(space);
  EXPECT_EQ(a.second, b.second) << in.width << " x " << in.height << " space " << static_cast<int>(space);
}

class Chromaticity : public PerTarget {};

TEST_P(Chromaticity, GivesTheScalarReferenceBytes) {
  for (ChromaticitySpace space : {ChromaticitySpace::rg, ChromaticitySpace::hs})
    for (auto [w, h] : {std::pair{320, 240}, std::pair{161, 7}, std::pair{5, 3}, std::pair{1, 1}})
      for (Texture t : {Texture::random, Texture::smooth}) expectSame(makePlanes(w, h, t, 5).view(), space);
}

TEST_P(Chromaticity, GivesTheScalarReferenceBytesOnEveryColourOfALattice) {
  // Steps of 15 levels reach 0 and 255 and every tie between channels.
  std::vector<std::uint8_t> r, g, b;
  for (int x = 0; x <= 255; x += 15)
    for (int y = 0; y <= 255; y += 15)
      for (int z = 0; z <= 255; z += 15) {
        r.push_back(static_cast<std::uint8_t>(x));
        g.push_back(static_cast<std::uint8_t>(y));
        b.push_back(static_cast<std::uint8_t>(z));
      }
  const int n = static_cast<int>(r.size());
  for (ChromaticitySpace space : {ChromaticitySpace::rg, ChromaticitySpace::hs})
    expectSame({r.data(), g.data(), b.data(), n, 1, n}, space);
}

TEST_P(Chromaticity, HasTheDefiningValuesAtKnownColours) {
  // Black, pure red, pure green, pure blue, a grey, yellow, a dark red.
  const std::array<std::uint8_t, 7> r{0, 255, 0, 0, 90, 200, 100}, g{0, 0, 255, 0, 90, 200, 0}, b{0, 0, 0, 255, 90, 0, 0};
  Output rg(7, 1), hs(7, 1);
  const ColourImage in{r.data(), g.data(), b.data(), 7, 1, 7};
  chromaticity(in, ChromaticitySpace::rg, rg.first.data(), rg.second.data(), rg.stride);
  chromaticity(in, ChromaticitySpace::hs, hs.first.data(), hs.second.data(), hs.stride);
  const std::array<int, 7> want_r{85, 255, 0, 0, 85, 128, 255}, want_g{85, 0, 255, 0, 85, 128, 0};
  // Hue: red 0, green a third of a turn (85.3), blue two thirds (170.7), yellow a sixth (42.7).
  const std::array<int, 7> want_h{0, 0, 85, 171, 0, 43, 0}, want_s{0, 255, 255, 255, 0, 255, 255};
  for (int i = 0; i < 7; ++i) {
    EXPECT_EQ(rg.first[i], want_r[i]) << "colour " << i;
    EXPECT_EQ(rg.second[i], want_g[i]) << "colour " << i;
    EXPECT_EQ(hs.first[i], want_h[i]) << "colour " << i;
    EXPECT_EQ(hs.second[i], want_s[i]) << "colour " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(AllTargets, Chromaticity, ::testing::ValuesIn(compiledTargets()), targetName);

}  // namespace
}  // namespace histvs::kernels::test
