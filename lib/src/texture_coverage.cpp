#include "histvs/texture_coverage.hpp"

#include "histvs/error.hpp"
#include "histvs_kernels/tile_range.hpp"

namespace histvs {

void TextureCoverageOptions::validate() const {
  if (tile < 2 || tile > 256) detail::fail("Texture tile size must be in 2..256 pixels, got ", tile, ".");
  if (max_range < 0 || max_range > 255) detail::fail("Texture max_range must be in 0..255, got ", max_range, ".");
}

double untexturedFraction(const GreyView& image, const TextureCoverageOptions& o) {
  o.validate();
  if (image.empty()) detail::fail("untexturedFraction needs an image, got an empty one.");
  const int tiles_u = image.width / o.tile, tiles_v = image.height / o.tile;
  if (tiles_u < 1 || tiles_v < 1)
    detail::fail("untexturedFraction needs an image of at least one ", o.tile, " x ", o.tile, " tile, got ",
                 image.width, " x ", image.height, ".");
  const long flat = kernels::flatTileCount(toKernel(image), o.tile, o.max_range);
  return static_cast<double>(flat) / (static_cast<double>(tiles_u) * tiles_v);
}

}  // namespace histvs
