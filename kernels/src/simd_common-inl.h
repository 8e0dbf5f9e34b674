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

// Unnormalised dI/du and dI/dv at the pixels p[0 .. Lanes(d)), p pointing at
// the first pixel of row v; multiply by gradientScale(kFilter).
template <GradientFilter kFilter, class D>
HWY_INLINE void GradientSums(D d, const std::uint8_t* p, std::ptrdiff_t stride, hn::Vec<D>& du, hn::Vec<D>& dv) {
  auto at = [&](int su, int sv) { return LoadPixels(d, p + static_cast<std::ptrdiff_t>(sv) * stride + su); };
  if constexpr (kFilter == GradientFilter::central) {
    du = hn::Sub(at(1, 0), at(-1, 0));
    dv = hn::Sub(at(0, 1), at(0, -1));
  } else if constexpr (kFilter == GradientFilter::sobel) {
    const auto two = hn::Set(d, 2.0f);
    const auto right = hn::Add(hn::MulAdd(two, at(1, 0), at(1, -1)), at(1, 1));
    const auto left = hn::Add(hn::MulAdd(two, at(-1, 0), at(-1, -1)), at(-1, 1));
    const auto down = hn::Add(hn::MulAdd(two, at(0, 1), at(-1, 1)), at(1, 1));
    const auto up = hn::Add(hn::MulAdd(two, at(0, -1), at(-1, -1)), at(1, -1));
    du = hn::Sub(right, left);
    dv = hn::Sub(down, up);
  } else {
    // ViSP's 7-tap filter, taps 2047, 913, 112 (see gradient.hpp).
    const auto t1 = hn::Set(d, 2047.0f), t2 = hn::Set(d, 913.0f), t3 = hn::Set(d, 112.0f);
    auto taps = [&](int su, int sv) {
      const auto d1 = hn::Sub(at(su, sv), at(-su, -sv));
      const auto d2 = hn::Sub(at(2 * su, 2 * sv), at(-2 * su, -2 * sv));
      const auto d3 = hn::Sub(at(3 * su, 3 * sv), at(-3 * su, -3 * sv));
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
