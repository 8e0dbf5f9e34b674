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

// Count of flat tiles among columns [begin, n) of lo/hi (column extremes of
// one band, n - begin a multiple of the tile). Extremes over each tile come
// by doubling: after the pass of step s, entry j holds the extreme of
// [j, j + 2s), so two overlapping windows of width `span` cover a tile.
template <class D>
long FlatTilesFromColumns(D d, std::uint8_t* lo, std::uint8_t* hi, int begin, int n, int tile, int max_range) {
  const int lanes = static_cast<int>(hn::Lanes(d));
  int span = 1;  // the largest power of two not above the tile
  while (span * 2 <= tile) span *= 2;
  for (int s = 1; s < span; s *= 2) {
    int i = begin;
    for (; i + lanes <= n - s; i += lanes) {
      hn::StoreU(hn::Min(hn::LoadU(d, lo + i), hn::LoadU(d, lo + i + s)), d, lo + i);
      hn::StoreU(hn::Max(hn::LoadU(d, hi + i), hn::LoadU(d, hi + i + s)), d, hi + i);
    }
    for (; i < n - s; ++i) {
      lo[i] = std::min(lo[i], lo[i + s]);
      hi[i] = std::max(hi[i], hi[i + s]);
    }
  }
  long flat = 0;
  for (int t = begin; t < n; t += tile) {
    const int range = std::max(hi[t], hi[t + tile - span]) - std::min(lo[t], lo[t + tile - span]);
    if (range <= max_range) ++flat;
  }
  return flat;
}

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
#if HWY_TARGET != HWY_SCALAR
  // The default 16-pixel tile is one 128-bit block of a vector (slices and
  // vectors start on multiples of 16), so its extremes reduce inside the
  // register by byte shifts within blocks; the result sits in each block's
  // first lane.
  const bool in_register = tile == 16 && lanes % 16 == 0;
  const auto block_first = hn::Eq(hn::And(hn::Iota(d, 0), hn::Set(d, 15)), hn::Zero(d));
  const auto limit = hn::Set(d, static_cast<std::uint8_t>(max_range));
#else
  const bool in_register = false;
#endif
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
#if HWY_TARGET != HWY_SCALAR
        if (in_register) {
          vlo = hn::Min(vlo, hn::ShiftRightBytes<8>(d, vlo));
          vhi = hn::Max(vhi, hn::ShiftRightBytes<8>(d, vhi));
          vlo = hn::Min(vlo, hn::ShiftRightBytes<4>(d, vlo));
          vhi = hn::Max(vhi, hn::ShiftRightBytes<4>(d, vhi));
          vlo = hn::Min(vlo, hn::ShiftRightBytes<2>(d, vlo));
          vhi = hn::Max(vhi, hn::ShiftRightBytes<2>(d, vhi));
          vlo = hn::Min(vlo, hn::ShiftRightBytes<1>(d, vlo));
          vhi = hn::Max(vhi, hn::ShiftRightBytes<1>(d, vhi));
          const auto is_flat = hn::And(block_first, hn::Not(hn::Gt(hn::Sub(vhi, vlo), limit)));
          flat += static_cast<long>(hn::CountTrue(d, is_flat));
          continue;
        }
#endif
        hn::StoreU(vlo, d, lo + c);
        hn::StoreU(vhi, d, hi + c);
      }
      const int begin = in_register ? c : 0;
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
      flat += FlatTilesFromColumns(d, lo, hi, begin, n, tile, max_range);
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
