// Vectorised flat-tile count, compiled once per Highway target by
// foreach_target.h: per band of tile rows, the column-wise min and max of
// the band in byte vectors, then the range of each tile from its columns.
#include <algorithm>
#include <cstdint>

#include "histvs_kernels/tile_range.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "tile_range_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace histvs::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

long FlatTileCountTarget(const GreyImage& image, int tile, int max_range) {
  if (tile < 1) return 0;
  const int tiles_u = image.width / tile, tiles_v = image.height / tile;
  if (tiles_u < 1 || tiles_v < 1) return 0;
  const hn::ScalableTag<std::uint8_t> d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  // Columns are done in slices of whole tiles that fit a stack buffer: no
  // allocation, any image width.
  constexpr int kColumns = 4096;
  HWY_ALIGN std::uint8_t lo[kColumns], hi[kColumns];
  const int slice = kColumns / tile * tile, used = tiles_u * tile;
  long flat = 0;
  for (int tv = 0; tv < tiles_v; ++tv) {
    const std::uint8_t* band = image.data + static_cast<std::ptrdiff_t>(tv) * tile * image.stride;
    for (int c0 = 0; c0 < used; c0 += slice) {
      const int n = std::min(slice, used - c0);
      int c = 0;
      for (; c + lanes <= n; c += lanes) {
        auto vlo = hn::LoadU(d, band + c0 + c), vhi = vlo;
        for (int r = 1; r < tile; ++r) {
          const auto x = hn::LoadU(d, band + static_cast<std::ptrdiff_t>(r) * image.stride + c0 + c);
          vlo = hn::Min(vlo, x);
          vhi = hn::Max(vhi, x);
        }
        hn::StoreU(vlo, d, lo + c);
        hn::StoreU(vhi, d, hi + c);
      }
      for (; c < n; ++c) {
        std::uint8_t a = band[c0 + c], b = a;
        for (int r = 1; r < tile; ++r) {
          const std::uint8_t x = band[static_cast<std::ptrdiff_t>(r) * image.stride + c0 + c];
          a = std::min(a, x);
          b = std::max(b, x);
        }
        lo[c] = a;
        hi[c] = b;
      }
      for (int t = 0; t < n; t += tile) {
        const int range = *std::max_element(hi + t, hi + t + tile) - *std::min_element(lo + t, lo + t + tile);
        if (range <= max_range) ++flat;
      }
    }
  }
  return flat;
}

}  // namespace histvs::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace histvs::kernels {

HWY_EXPORT(FlatTileCountTarget);

long flatTileCount(const GreyImage& image, int tile, int max_range) {
  return HWY_DYNAMIC_DISPATCH(FlatTileCountTarget)(image, tile, max_range);
}

}  // namespace histvs::kernels
#endif  // HWY_ONCE
