// Per-target helpers shared by the vectorised passes: 8-bit pixel loads,
// image gradients (the same filters as gradient.hpp) and the 8 x N transpose
// that turns one vector per quantity into one 8-float row per pixel.
//
// Re-included once per Highway target by foreach_target.h, hence the toggled
// include guard instead of #pragma once.
#if defined(HISTVS_KERNELS_SIMD_COMMON_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef HISTVS_KERNELS_SIMD_COMMON_INL_H_
#undef HISTVS_KERNELS_SIMD_COMMON_INL_H_
#else
#define HISTVS_KERNELS_SIMD_COMMON_INL_H_
#endif

#include <cstddef>
#include <cstdint>

#include <hwy/highway.h>

#include "histvs_kernels/types.hpp"

HWY_BEFORE_NAMESPACE();
namespace histvs::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The passes compute at most 8 lanes: one pixel's row of moments is 8 floats,
// so an 8-lane vector matches one row add and the transpose below stays a
// fixed 8 x 8 (AVX3 then runs its 256-bit instructions with AVX-512VL).
using RowTag = hn::CappedTag<float, 8>;

// kCount float sums per lane, moved into double (`total`, kCount entries) by
// flushInto before float rounding grows: the passes count their blocks and
// flush every few of them.
template <int kCount, class D>
struct LaneSums {
  hn::Vec<D> sum[kCount];
  int blocks = 0;

  explicit LaneSums(D d) {
    for (auto& s : sum) s = hn::Zero(d);
  }

  void flushInto(D d, double* total) {
    constexpr std::size_t kLanes = hn::MaxLanes(D());
    HWY_ALIGN float lanes[kLanes];
    for (int i = 0; i < kCount; ++i) {
      hn::Store(sum[i], d, lanes);
      for (std::size_t j = 0; j < kLanes; ++j) total[i] += lanes[j];
      sum[i] = hn::Zero(d);
    }
    blocks = 0;
  }
};

template <class D>
HWY_INLINE hn::Vec<D> LoadPixels(D d, const std::uint8_t* p) {
  const hn::Rebind<std::uint8_t, D> d8;
  const hn::Rebind<std::int32_t, D> di;
  return hn::ConvertTo(d, hn::PromoteTo(di, hn::LoadU(d8, p)));
}

// The filter's normalisation; the integer-tap sums below are exact in float
// (|sum| < 2^24), so one product by this factor is the only rounding.
constexpr float gradientScale(GradientFilter f) {
  return f == GradientFilter::central ? 0.5f : f == GradientFilter::sobel ? 0.125f : 1.0f / 8418.0f;
}

// I(p) - I(q) for Lanes(d) pixels, in 16-bit lanes (exact: |I(p) - I(q)| <=
// 255), and into float: one conversion per difference instead of one per
// pixel load (the photometric pass is bound by its vector instructions).
template <class D>
HWY_INLINE hn::Vec<hn::Rebind<std::int16_t, D>> Difference16(D, const std::uint8_t* p, const std::uint8_t* q) {
  const hn::Rebind<std::uint8_t, D> d8;
  const hn::Rebind<std::int16_t, D> d16;
  return hn::Sub(hn::PromoteTo(d16, hn::LoadU(d8, p)), hn::PromoteTo(d16, hn::LoadU(d8, q)));
}

template <class D>
HWY_INLINE hn::Vec<D> ToFloat(D d, hn::Vec<hn::Rebind<std::int16_t, D>> v) {
  return hn::ConvertTo(d, hn::PromoteTo(hn::Rebind<std::int32_t, D>(), v));
}

// Unnormalised dI/du and dI/dv at the pixels p[0 .. Lanes(d)), p pointing at
// the first pixel of row v; multiply by gradientScale(kFilter). Every filter
// is a sum of differences of opposite taps, each exact in 16 bits (Sobel's
// whole sums too, |sum| <= 1020), so the values are those of the taps
// converted one by one.
template <GradientFilter kFilter, class D>
HWY_INLINE void GradientSums(D d, const std::uint8_t* p, std::ptrdiff_t stride, hn::Vec<D>& du, hn::Vec<D>& dv) {
  auto at = [&](int su, int sv) { return p + static_cast<std::ptrdiff_t>(sv) * stride + su; };
  // I(su, sv) - I(-su, -sv) about the pixel.
  auto opposite = [&](int su, int sv) { return Difference16(d, at(su, sv), at(-su, -sv)); };
  if constexpr (kFilter == GradientFilter::central) {
    du = ToFloat(d, opposite(1, 0));
    dv = ToFloat(d, opposite(0, 1));
  } else if constexpr (kFilter == GradientFilter::sobel) {
    // 2 (I(1, 0) - I(-1, 0)) + (I(1, -1) - I(-1, -1)) + (I(1, 1) - I(-1, 1)), and its transpose.
    const auto across = [&](int su, int sv) { return Difference16(d, at(su, sv), at(-su, sv)); };
    const auto down = [&](int su, int sv) { return Difference16(d, at(su, sv), at(su, -sv)); };
    const auto h = opposite(1, 0), v = opposite(0, 1);
    du = ToFloat(d, hn::Add(hn::Add(h, h), hn::Add(across(1, -1), across(1, 1))));
    dv = ToFloat(d, hn::Add(hn::Add(v, v), hn::Add(down(-1, 1), down(1, 1))));
  } else {
    // ViSP's 7-tap filter, taps 2047, 913, 112 (see gradient.hpp).
    const auto t1 = hn::Set(d, 2047.0f), t2 = hn::Set(d, 913.0f), t3 = hn::Set(d, 112.0f);
    auto taps = [&](int su, int sv) {
      const auto d1 = ToFloat(d, opposite(su, sv));
      const auto d2 = ToFloat(d, opposite(2 * su, 2 * sv));
      const auto d3 = ToFloat(d, opposite(3 * su, 3 * sv));
      return hn::MulAdd(t1, d1, hn::MulAdd(t2, d2, hn::Mul(t3, d3)));
    };
    du = taps(1, 0);
    dv = taps(0, 1);
  }
}

// The 8 x 8 transpose of one vector per quantity (lane j = pixel j) into
// one vector per pixel (lane c = quantity c), for 8-lane vectors: each
// pixel's 8 quantities become one row that the scatter adds with one vector
// op (docs/derivation.md [one-pass-moments]). Per 128-bit block: 4 x 4 transposes of quantities 0-3 and
// 4-7, then the blocks are paired.
#if HWY_TARGET != HWY_SCALAR
template <class D>
HWY_INLINE void Transpose8(D d, const hn::Vec<D> (&q)[8], hn::Vec<D> (&row)[8]) {
  static_assert(hn::MaxLanes(D()) == 8);
  const hn::Repartition<double, D> dd;
  hn::Vec<D> lo[4], hi[4];
  auto transpose4 = [&](const hn::Vec<D>* r, hn::Vec<D>* out) {
    const auto t0 = hn::BitCast(dd, hn::InterleaveLower(d, r[0], r[1]));
    const auto t1 = hn::BitCast(dd, hn::InterleaveUpper(d, r[0], r[1]));
    const auto t2 = hn::BitCast(dd, hn::InterleaveLower(d, r[2], r[3]));
    const auto t3 = hn::BitCast(dd, hn::InterleaveUpper(d, r[2], r[3]));
    out[0] = hn::BitCast(d, hn::InterleaveLower(dd, t0, t2));
    out[1] = hn::BitCast(d, hn::InterleaveUpper(dd, t0, t2));
    out[2] = hn::BitCast(d, hn::InterleaveLower(dd, t1, t3));
    out[3] = hn::BitCast(d, hn::InterleaveUpper(dd, t1, t3));
  };
  transpose4(q, lo);
  transpose4(q + 4, hi);
  for (int j = 0; j < 4; ++j) {
    row[j] = hn::ConcatLowerLower(d, hi[j], lo[j]);
    row[j + 4] = hn::ConcatUpperUpper(d, hi[j], lo[j]);
  }
}
#endif

// Writes q[c] (c = 0..7, one vector per quantity, lane j = pixel j) as
// out[kStride j + c], one 8-float row per pixel, rows kStride floats apart.
template <int kStride = 8, class D>
HWY_INLINE void StoreRows8(D d, const hn::Vec<D> (&q)[8], float* HWY_RESTRICT out) {
  constexpr std::size_t kLanes = hn::MaxLanes(D());
#if HWY_TARGET != HWY_SCALAR
  if constexpr (kLanes == 8) {
    hn::Vec<D> row[8];
    Transpose8(d, q, row);
    for (int j = 0; j < 8; ++j) hn::StoreU(row[j], d, out + kStride * j);
    return;
  } else if constexpr (kLanes == 4) {
    const hn::Repartition<double, D> dd;
    auto transpose4 = [&](const hn::Vec<D>* r, float* o) {
      const auto t0 = hn::BitCast(dd, hn::InterleaveLower(d, r[0], r[1]));
      const auto t1 = hn::BitCast(dd, hn::InterleaveUpper(d, r[0], r[1]));
      const auto t2 = hn::BitCast(dd, hn::InterleaveLower(d, r[2], r[3]));
      const auto t3 = hn::BitCast(dd, hn::InterleaveUpper(d, r[2], r[3]));
      hn::StoreU(hn::BitCast(d, hn::InterleaveLower(dd, t0, t2)), d, o);
      hn::StoreU(hn::BitCast(d, hn::InterleaveUpper(dd, t0, t2)), d, o + kStride);
      hn::StoreU(hn::BitCast(d, hn::InterleaveLower(dd, t1, t3)), d, o + 2 * kStride);
      hn::StoreU(hn::BitCast(d, hn::InterleaveUpper(dd, t1, t3)), d, o + 3 * kStride);
    };
    transpose4(q, out);
    transpose4(q + 4, out + 4);
    return;
  }
#endif
  HWY_ALIGN float lanes[8 * kLanes];
  for (int c = 0; c < 8; ++c) hn::StoreU(q[c], d, lanes + c * kLanes);
  for (std::size_t j = 0; j < kLanes; ++j)
    for (int c = 0; c < 8; ++c) out[kStride * j + c] = lanes[c * kLanes + j];
}

}  // namespace histvs::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // HISTVS_KERNELS_SIMD_COMMON_INL_H_
