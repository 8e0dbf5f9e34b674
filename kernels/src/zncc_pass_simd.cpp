// Vectorised zero-mean normalised photometric pass, compiled once per
// Highway target by foreach_target.h: per tile, vectors of pixels compute
// L_I (docs/derivation.md [luminance-interaction]) and accumulate the 43
// sums of zncc_pass.hpp in float lanes, moved into double every
// kFlushBlocks vectors.
#include <algorithm>
#include <cstdint>
#include <type_traits>

#include "histvs_kernels/zncc_pass.hpp"

#ifndef HISTVS_KERNELS_ZNCC_PASS_SIMD_SHARED_
#define HISTVS_KERNELS_ZNCC_PASS_SIMD_SHARED_
namespace histvs::kernels::zncc_simd {
// Vectors per lane before the move into double: sum I^2, sum D^2 and
// sum I D stay exact float integers (at most kFlushBlocks * 255^2 per lane),
// and float rounding near 1e-6 relative, as in the photometric pass.
constexpr int kFlushBlocks = 128;
}  // namespace histvs::kernels::zncc_simd
#endif  // HISTVS_KERNELS_ZNCC_PASS_SIMD_SHARED_

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "zncc_pass_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "simd_common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace histvs::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using namespace histvs::kernels::zncc_simd;

template <class D>
using ZnccAccumulators = LaneSums<kZnccSums, D>;

struct ZnccRow {
  const std::uint8_t* current = nullptr;   // pixel (0, v)
  const std::uint8_t* desired = nullptr;   // pixel (0, v)
  const std::uint8_t* gradient = nullptr;  // pixel (0, v)
  std::ptrdiff_t gradient_stride = 0;
  const float* depth = nullptr;  // pixel (0, v), null for constant Z
  float y = 0, iz = 0, kx = 0, ky = 0, u0 = 0, inv_px = 0;
  float low = 1, high = 254;
  float pv = 0, pu0 = 0, pu_step = 0;  // v' of the row; u' = pu0 + pu_step u
};

// Pixels u + skip .. u + Lanes(d) of the row; the first `skip` lanes belong
// to the previous block, and pixels outside the valid range in either image
// are left out: both count for nothing.
template <GradientFilter kFilter, bool kDepthMap, bool kPlane, class D>
HWY_INLINE void AccumulateBlock(D d, const ZnccRow& r, int u, int skip, ZnccAccumulators<D>& acc, double* total) {
  using V = hn::Vec<D>;
  V du, dv;
  GradientSums<kFilter>(d, r.gradient + u, r.gradient_stride, du, dv);
  V ix = hn::Mul(du, hn::Set(d, r.kx));
  V iy = hn::Mul(dv, hn::Set(d, r.ky));
  V i = LoadPixels(d, r.current + u);
  V dd = LoadPixels(d, r.desired + u);
  const V one = hn::Set(d, 1.0f), low = hn::Set(d, r.low), high = hn::Set(d, r.high);
  auto keep = hn::And(hn::And(hn::Ge(i, low), hn::Le(i, high)), hn::And(hn::Ge(dd, low), hn::Le(dd, high)));
  if (skip > 0) keep = hn::AndNot(hn::FirstN(d, static_cast<std::size_t>(skip)), keep);
  ix = hn::IfThenElseZero(keep, ix);
  iy = hn::IfThenElseZero(keep, iy);
  i = hn::IfThenElseZero(keep, i);
  dd = hn::IfThenElseZero(keep, dd);
  const V count = hn::IfThenElseZero(keep, one);
  V iz = hn::Set(d, r.iz);
  if constexpr (kDepthMap) iz = hn::Div(one, hn::LoadU(d, r.depth + u));
  const V x = hn::Mul(hn::Iota(d, static_cast<float>(u) - r.u0), hn::Set(d, r.inv_px));
  const V y = hn::Set(d, r.y);
  const V xy = hn::Mul(x, y);
  const V l[6] = {hn::Mul(ix, iz),
                  hn::Mul(iy, iz),
                  hn::Neg(hn::Mul(hn::MulAdd(x, ix, hn::Mul(y, iy)), iz)),
                  hn::NegMulSub(xy, ix, hn::Mul(hn::Set(d, 1.0f + r.y * r.y), iy)),
                  hn::MulAdd(hn::MulAdd(x, x, one), ix, hn::Mul(xy, iy)),
                  hn::MulSub(x, iy, hn::Mul(y, ix))};
  acc.sum[kZnccCount] = hn::Add(acc.sum[kZnccCount], count);
  acc.sum[kZnccSumI] = hn::Add(acc.sum[kZnccSumI], i);
  acc.sum[kZnccSumII] = hn::MulAdd(i, i, acc.sum[kZnccSumII]);
  acc.sum[kZnccSumD] = hn::Add(acc.sum[kZnccSumD], dd);
  acc.sum[kZnccSumDD] = hn::MulAdd(dd, dd, acc.sum[kZnccSumDD]);
  acc.sum[kZnccSumID] = hn::MulAdd(i, dd, acc.sum[kZnccSumID]);
  int k = kZnccSumLL;
  for (int a = 0; a < 6; ++a) {
    acc.sum[kZnccSumL + a] = hn::Add(acc.sum[kZnccSumL + a], l[a]);
    acc.sum[kZnccSumIL + a] = hn::MulAdd(i, l[a], acc.sum[kZnccSumIL + a]);
    acc.sum[kZnccSumDL + a] = hn::MulAdd(dd, l[a], acc.sum[kZnccSumDL + a]);
    for (int b = a; b < 6; ++b, ++k) acc.sum[k] = hn::MulAdd(l[a], l[b], acc.sum[k]);
  }
  if constexpr (kPlane) {
    const V pu = hn::IfThenElseZero(keep, hn::MulAdd(hn::Iota(d, static_cast<float>(u)), hn::Set(d, r.pu_step),
                                                     hn::Set(d, r.pu0)));
    const V pv = hn::IfThenElseZero(keep, hn::Set(d, r.pv));
    acc.sum[kZnccSumU] = hn::Add(acc.sum[kZnccSumU], pu);
    acc.sum[kZnccSumV] = hn::Add(acc.sum[kZnccSumV], pv);
    acc.sum[kZnccSumUU] = hn::MulAdd(pu, pu, acc.sum[kZnccSumUU]);
    acc.sum[kZnccSumUV] = hn::MulAdd(pu, pv, acc.sum[kZnccSumUV]);
    acc.sum[kZnccSumVV] = hn::MulAdd(pv, pv, acc.sum[kZnccSumVV]);
    acc.sum[kZnccSumUI] = hn::MulAdd(pu, i, acc.sum[kZnccSumUI]);
    acc.sum[kZnccSumVI] = hn::MulAdd(pv, i, acc.sum[kZnccSumVI]);
    acc.sum[kZnccSumUD] = hn::MulAdd(pu, dd, acc.sum[kZnccSumUD]);
    acc.sum[kZnccSumVD] = hn::MulAdd(pv, dd, acc.sum[kZnccSumVD]);
    for (int a = 0; a < 6; ++a) {
      acc.sum[kZnccSumUL + a] = hn::MulAdd(pu, l[a], acc.sum[kZnccSumUL + a]);
      acc.sum[kZnccSumVL + a] = hn::MulAdd(pv, l[a], acc.sum[kZnccSumVL + a]);
    }
  }
  if (++acc.blocks >= kFlushBlocks) acc.flushInto(d, total);
}

template <GradientFilter kFilter, bool kDepthMap, bool kPlane>
void Pass(const ZnccPassInput& in, double* sums) {
  const RowTag d;
  const hn::CappedTag<float, 1> d1;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const Intrinsics& cam = in.camera;
  ZnccRow r;
  r.gradient_stride = in.gradient_image.stride;
  r.iz = static_cast<float>(1.0 / in.depth.constant_z);
  r.kx = static_cast<float>(cam.px) * gradientScale(kFilter);
  r.ky = static_cast<float>(cam.py) * gradientScale(kFilter);
  r.u0 = static_cast<float>(cam.u0);
  r.inv_px = static_cast<float>(1.0 / cam.px);
  r.low = static_cast<float>(in.valid_low);
  r.high = static_cast<float>(in.valid_high);
  ZnccAccumulators<RowTag> acc(d);
  ZnccAccumulators<hn::CappedTag<float, 1>> acc1(d1);
  for (int t = 0; t < in.tile_count; ++t) {
    const Tile& tile = in.tiles[t];
    double* total = sums + static_cast<std::ptrdiff_t>(t) * kZnccSums;
    const int width = tile.u_end - tile.u_begin;
    r.pu_step = 1.0f / static_cast<float>(width);
    r.pu0 = static_cast<float>(tileU(tile, 0));
    for (int v = tile.v_begin; v < tile.v_end; ++v) {
      r.pv = static_cast<float>(tileV(tile, v));
      r.current = in.current.data + static_cast<std::ptrdiff_t>(v) * in.current.stride;
      r.desired = in.desired.data + static_cast<std::ptrdiff_t>(v) * in.desired.stride;
      r.gradient = in.gradient_image.data + static_cast<std::ptrdiff_t>(v) * in.gradient_image.stride;
      if constexpr (kDepthMap) r.depth = in.depth.data + static_cast<std::ptrdiff_t>(v) * in.depth.stride;
      r.y = static_cast<float>((v - cam.v0) / cam.py);
      if (width >= lanes) {
        // The last block is shifted back to end at the tile's edge.
        for (int u = tile.u_begin; u < tile.u_end; u += lanes) {
          const int start = std::min(u, tile.u_end - lanes);
          AccumulateBlock<kFilter, kDepthMap, kPlane>(d, r, start, u - start, acc, total);
        }
      } else {
        for (int u = tile.u_begin; u < tile.u_end; ++u)
          AccumulateBlock<kFilter, kDepthMap, kPlane>(d1, r, u, 0, acc1, total);
      }
    }
    acc.flushInto(d, total);
    acc1.flushInto(d1, total);
  }
}

void ZnccPassTarget(const ZnccPassInput& in, double* sums) {
  std::fill(sums, sums + static_cast<std::ptrdiff_t>(in.tile_count) * kZnccSums, 0.0);
  const bool depth_map = in.depth.data != nullptr;
  auto run = [&](auto filter) {
    constexpr GradientFilter kFilter = decltype(filter)::value;
    if (depth_map)
      in.plane ? Pass<kFilter, true, true>(in, sums) : Pass<kFilter, true, false>(in, sums);
    else
      in.plane ? Pass<kFilter, false, true>(in, sums) : Pass<kFilter, false, false>(in, sums);
  };
  switch (in.gradient) {
    case GradientFilter::central:
      run(std::integral_constant<GradientFilter, GradientFilter::central>());
      break;
    case GradientFilter::sobel:
      run(std::integral_constant<GradientFilter, GradientFilter::sobel>());
      break;
    case GradientFilter::visp7:
      run(std::integral_constant<GradientFilter, GradientFilter::visp7>());
      break;
  }
}

}  // namespace histvs::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace histvs::kernels {

HWY_EXPORT(ZnccPassTarget);

void znccPass(const ZnccPassInput& in, double* sums) { HWY_DYNAMIC_DISPATCH(ZnccPassTarget)(in, sums); }

}  // namespace histvs::kernels
#endif  // HWY_ONCE
