#include <algorithm>

#include "histvs_kernels/tile_range.hpp"

namespace histvs::kernels {

long flatTileCountScalar(const GreyImage& image, int tile, int max_range) {
  if (tile < 1) return 0;
  long flat = 0;
  for (int tv = 0; tv + tile <= image.height; tv += tile)
    for (int tu = 0; tu + tile <= image.width; tu += tile) {
      int lo = 255, hi = 0;
      for (int v = tv; v < tv + tile; ++v)
        for (int u = tu; u < tu + tile; ++u) {
          const int g = image.data[static_cast<std::ptrdiff_t>(v) * image.stride + u];
          lo = std::min(lo, g);
          hi = std::max(hi, g);
        }
      if (hi - lo <= max_range) ++flat;
    }
  return flat;
}

}  // namespace histvs::kernels
