// flatTileCount (vectorised) against flatTileCountScalar, on every compiled
// target the CPU runs: the same count, exactly, for flat, textured and mixed
// images of any size, stride and tile.
#include <gtest/gtest.h>

#include "histvs_kernels/simd.hpp"
#include "histvs_kernels/tile_range.hpp"
#include "kernel_test_support.hpp"

namespace histvs::kernels::test {
namespace {

// A textured image with flat rectangles of one grey level, and a ramp of
// one level per tile row, so that counts depend on max_range.
TestImage mixedImage(int width, int height) {
  TestImage img = makeImage(width, height, Texture::random, 3);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      std::uint8_t& g = img.pixels[static_cast<std::size_t>(v) * img.stride + u];
      if (u < width / 3) g = 40;
      if (v > height / 2 && u > width / 2) g = static_cast<std::uint8_t>(100 + (v / 5) % 3);
    }
  return img;
}

class TileRange : public PerTarget {};

TEST_P(TileRange, CountsTheSameFlatTilesAsTheScalarReference) {
  for (auto [w, h] : {std::pair{320, 240}, std::pair{161, 97}, std::pair{7, 5}, std::pair{4400, 40}})
    for (int tile : {1, 2, 7, 16, 33})
      for (int range : {0, 1, 2, 255}) {
        const TestImage img = mixedImage(w, h);
        const long expected = flatTileCountScalar(img.view(), tile, range);
        EXPECT_EQ(flatTileCount(img.view(), tile, range), expected)
            << w << "x" << h << " tile " << tile << " range " << range;
        if (tile == 16 && range == 1 && w == 320) {
          EXPECT_GT(expected, 0);
        }
      }
}

TEST_P(TileRange, AFlatImageIsAllFlatAndNoiseIsNot) {
  TestImage flat = makeImage(64, 48, Texture::random, 1);
  for (auto& g : flat.pixels) g = 17;
  EXPECT_EQ(flatTileCount(flat.view(), 16, 0), 12);
  const TestImage noise = makeImage(64, 48, Texture::random, 2);
  EXPECT_EQ(flatTileCount(noise.view(), 16, 1), 0);
  EXPECT_EQ(flatTileCount(noise.view(), 0, 1), 0);
}

INSTANTIATE_TEST_SUITE_P(AllTargets, TileRange, ::testing::ValuesIn(compiledTargets()), targetName);

}  // namespace
}  // namespace histvs::kernels::test
