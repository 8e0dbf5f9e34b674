// Vectorised gradient-orientation histogram pass, compiled once per Highway
// target by foreach_target.h. Two walks:
// - By level (the kernel form at constant depth, the default): bands of rows
//   go by once; each pixel's gradient level, magnitude and q are computed
//   once, and each pixel adds a row of 8 floats to its level's row in the
//   table of every window holding it, the intensity pass's walk with the
//   gradient's magnitude as a weight (docs/derivation.md
//   [orientation-level-moments]); the levels' bins apply once per window.
// - Window by window (the spline form, depth maps): per window and window
//   row, vectors of pixels compute the gradient, its magnitude and level,
//   the flow-Jacobian terms and the window's kernel weights
//   ([orientation-kernel-form], [orientation-spline-form]); transposes make
//   a pixel's 20 quantities one row (padded to 24), added to its base bin's
//   row of a float table, flushed into the double table every few rows so
//   that float sums stay short.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <type_traits>

#include "histvs_kernels/orientation_pass.hpp"

#ifndef HISTVS_KERNELS_ORIENTATION_PASS_SIMD_SHARED_
#define HISTVS_KERNELS_ORIENTATION_PASS_SIMD_SHARED_
namespace histvs::kernels::orientation_simd {
constexpr int kPadded = 24;            // kOrientationColumns rounded up to three 8-float rows
constexpr int kMaxBins = 64;           // OrientationServoOptions allows 4..64
constexpr int kFlushPixels = 2048;     // pixel visits between flushes into double (window by window)
constexpr int kMaxLanes = 16;          // of the widest vector any walk uses
// Windows the level pass takes in one call (a 16 x 16 grid); more go one
// by one.
constexpr int kMaxLevelWindows = 256;

// A window's width rounded up to whole vectors of every target.
inline int paddedWidth(const Window& w) {
  return (std::max(w.u_end - w.u_begin, 0) + kMaxLanes - 1) / kMaxLanes * kMaxLanes;
}

inline std::size_t windowScratchFloats(const OrientationPassInput& in) {
  return 2 * (static_cast<std::size_t>(std::max(in.image.width, 0)) + kMaxLanes);
}

// The level pass's scratch, 64-byte aligned: per image column the row's
// gradient, the column's x, and a band's m, q and table offsets; per window
// its F1, F2 per column (used for group leaders), padded, its float level
// tables and its double level sums.
constexpr int kLevelRow = 8;  // floats of a level's row: the 8 sums of [orientation-level-moments]
constexpr std::size_t kLevelFloats = static_cast<std::size_t>(kOrientationLevels) * kLevelRow;
constexpr int kLevelRowLog2 = 3;  // the pass computes offsets by shifts
static_assert(kLevelRow == 1 << kLevelRowLog2);
// Copies of a window's float level table, chosen by column parity: pixels
// next to each other, which often share a level, add to different copies,
// so an add need not wait for the previous one's store.
constexpr int kLevelCopies = 2;
// Pixel visits of a window between flushes of its float tables into double
// (each accumulator then takes at most half of them); a window of a 5 x 5
// grid on 320 x 240 images is never flushed before it ends.
constexpr int kLevelFlushVisits = 8192;
constexpr std::size_t kAlignFloats = 16;
// Image rows per band of the level pass, on a fixed grid of image rows, so
// that every window meets the same bands whichever windows it is walked with.
constexpr int kLevelBand = 16;
constexpr int kMaxActive = 3;  // windows of a group one walk of a band adds to

struct LevelScratch {
  float *gx, *gy, *x, *m, *q;
  std::int32_t* at;  // per pixel of the band: its row's offset in a table copy (its level's)
  float* factors;  // per window: 2 kLevelRow floats per column (F1, then F2)
  float* tables;   // per window: kLevelCopies x kLevelFloats
  double* sums;    // per window: kLevelFloats
  int offset[kMaxLevelWindows];  // of a window's factors, in columns
};

inline std::size_t levelColumnFloats(const OrientationPassInput& in) {
  return (static_cast<std::size_t>(std::max(in.image.width, 0)) + kMaxLanes + kAlignFloats - 1) / kAlignFloats *
         kAlignFloats;
}

inline std::size_t levelScratchFloats(const OrientationPassInput& in) {
  if (in.window_count > kMaxLevelWindows) return 0;
  std::size_t columns = 0;
  for (int k = 0; k < in.window_count; ++k) columns += static_cast<std::size_t>(paddedWidth(in.windows[k]));
  const auto n = static_cast<std::size_t>(std::max(in.window_count, 0));
  return kAlignFloats + (3 + 3 * kLevelBand) * levelColumnFloats(in) + 2 * kLevelRow * columns +
         n * (kLevelCopies + 2) * kLevelFloats;
}

inline LevelScratch carveLevels(const OrientationPassInput& in, float* scratch) {
  constexpr std::uintptr_t bytes = kAlignFloats * sizeof(float);
  const auto addr = reinterpret_cast<std::uintptr_t>(scratch);
  float* p = scratch + (((addr + bytes - 1) & ~(bytes - 1)) - addr) / sizeof(float);
  const std::size_t column = levelColumnFloats(in);
  LevelScratch s;
  s.gx = p;
  s.gy = s.gx + column;
  s.x = s.gy + column;
  s.m = s.x + column;
  s.q = s.m + kLevelBand * column;
  s.at = reinterpret_cast<std::int32_t*>(s.q + kLevelBand * column);
  int columns = 0;
  for (int k = 0; k < in.window_count; ++k) {
    s.offset[k] = columns;
    columns += paddedWidth(in.windows[k]);
  }
  s.factors = s.q + 2 * kLevelBand * column;
  s.tables = s.factors + 2 * kLevelRow * static_cast<std::size_t>(columns);
  s.sums = reinterpret_cast<double*>(s.tables + static_cast<std::size_t>(in.window_count) * kLevelCopies * kLevelFloats);
  return s;
}

// The first octant's levels (docs/derivation.md [orientation-levels]): a
// gradient folded onto it, t = lo / hi in [0, 1] (lo, hi its smaller and
// larger component's magnitude), is at the level k of 0..32 with
// tan((k - 1/2) d) < t < tan((k + 1/2) d), d = 2 pi / 256. Per k below 32
// the upper edge tan((k + 1/2) d) and the direction (cos k d, sin k d);
// level 32 is the diagonal.
constexpr int kOctantLevels = kOrientationLevels / 8;
struct OctantLevels {
  float upper[kOctantLevels], c[kOctantLevels], s[kOctantLevels];
};

inline const OctantLevels& octantLevels() {
  static const OctantLevels table = [] {
    OctantLevels t;
    const double* directions = orientationLevelDirections();
    for (int k = 0; k < kOctantLevels; ++k) {
      t.upper[k] = static_cast<float>(std::tan((k + 0.5) * 2 * M_PI / kOrientationLevels));
      t.c[k] = static_cast<float>(directions[2 * k]);
      t.s[k] = static_cast<float>(directions[2 * k + 1]);
    }
    return t;
  }();
  return table;
}

}  // namespace histvs::kernels::orientation_simd
#endif  // HISTVS_KERNELS_ORIENTATION_PASS_SIMD_SHARED_

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "orientation_pass_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "chained_walk-inl.h"
#include "simd_common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace histvs::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using namespace histvs::kernels::orientation_simd;

// A square root per vector was much of the orientations' cost
// (docs/multicue.md "Cost"): the hardware estimate of 1/sqrt(x) (12 bits or
// better) and one Newton step replace it. Highway's scalar and emulated
// targets estimate it far more coarsely, so they keep the exact operations.
// (The level search needs lo / hi only to a fraction of a level: the bare
// estimate of 1 / hi.)
constexpr bool kExactDivision = HWY_TARGET == HWY_SCALAR || HWY_TARGET == HWY_EMU128;

template <class D, class V = hn::Vec<D>>
HWY_INLINE V ReciprocalSqrt(D d, V x) {
  if constexpr (kExactDivision) return hn::Div(hn::Set(d, 1.0f), hn::Sqrt(x));
  const V r = hn::ApproximateReciprocalSqrt(x);
  return hn::Mul(r, hn::NegMulAdd(hn::Mul(hn::Set(d, 0.5f), x), hn::Mul(r, r), hn::Set(d, 1.5f)));
}

// table[i] for each lane's i in 0..31: two registers' lanes on AVX-512,
// four on AVX2 (whose gathers cost more than the permutes and blends).
template <class D, class VI>
HWY_INLINE hn::Vec<D> Lookup32(D d, const float* HWY_RESTRICT table, VI i) {
#if HWY_TARGET <= HWY_AVX3 && HWY_ARCH_X86
  if constexpr (hn::MaxLanes(D()) == 16) {
    return hn::Vec<D>{_mm512_permutex2var_ps(hn::LoadU(d, table).raw, i.raw, hn::LoadU(d, table + 16).raw)};
  }
#endif
#if HWY_TARGET <= HWY_AVX2 && HWY_ARCH_X86
  if constexpr (hn::MaxLanes(D()) == 8) {
    const __m256i idx = i.raw;
    auto part = [&](int p) { return _mm256_permutevar8x32_ps(hn::LoadU(d, table + 8 * p).raw, idx); };
    // Bits 3 and 4 of the index, moved to the sign bit that blendv reads.
    const __m256 bit3 = _mm256_castsi256_ps(_mm256_slli_epi32(idx, 28));
    const __m256 bit4 = _mm256_castsi256_ps(_mm256_slli_epi32(idx, 27));
    return hn::Vec<D>{
        _mm256_blendv_ps(_mm256_blendv_ps(part(0), part(1), bit3), _mm256_blendv_ps(part(2), part(3), bit3), bit4)};
  }
#endif
  return hn::GatherIndex(d, table, i);
}

// floor(v) for v in [0, 2^31): Highway's ConvertTo also saturates what
// overflows, four more operations on x86.
template <class DI, class V>
HWY_INLINE hn::Vec<DI> FloorNonNegative(DI di, V v) {
#if HWY_TARGET <= HWY_AVX3 && HWY_ARCH_X86
  if constexpr (hn::MaxLanes(DI()) == 16) return hn::Vec<DI>{_mm512_cvttps_epi32(v.raw)};
#endif
#if HWY_TARGET <= HWY_AVX2 && HWY_ARCH_X86
  if constexpr (hn::MaxLanes(DI()) == 8) return hn::Vec<DI>{_mm256_cvttps_epi32(v.raw)};
#endif
  return hn::ConvertTo(di, v);
}

// A vector of pixels' gradient magnitude m, angle level (0..255), and the
// level's direction (ex, ey) (docs/derivation.md [orientation-levels]),
// without an arctangent ([orientation-level-search]). The gradient folds
// onto the first octant; there a rough arctangent of t = lo / hi (within
// 0.16 of a level) gives the level k or k - 1, and the level's upper edge
// decides between them; the level and its direction unfold with the octant.
// Axes and diagonals (t = 0, 1) are level centres, so no edge is near them.
// m is zero where the gradient vanishes (keep false).
template <class D>
struct PixelLevels {
  hn::Vec<D> m, ex, ey;
  hn::Vec<hn::RebindToSigned<D>> level;
  hn::Mask<D> keep;
};

template <class D, class V = hn::Vec<D>>
HWY_INLINE PixelLevels<D> LevelsOf(D d, const OctantLevels& oct, V gx, V gy) {
  const hn::RebindToSigned<D> di;
  using VI = hn::Vec<decltype(di)>;
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  PixelLevels<D> o;
  // m = m^2 / m, from 1/m.
  const V m2 = hn::MulAdd(gx, gx, hn::Mul(gy, gy));
  o.keep = hn::Gt(m2, zero);
  o.m = hn::Mul(m2, hn::IfThenElseZero(o.keep, ReciprocalSqrt(d, hn::IfThenElse(o.keep, m2, one))));
  const V ax = hn::Abs(gx), ay = hn::Abs(gy);
  const V hi = hn::Max(ax, ay), lo = hn::Min(ax, ay);
  const auto swap = hn::Gt(ay, ax);
  // s ~ atan(t) / d by atan t ~ t (pi/4 + 0.273 (1 - t)), at most 0.16 of a
  // level off, so that floor(s) is k or k - 1 (and 32 only if k is).
  constexpr double kPerRad = kOrientationLevels / (2 * M_PI);
  const V t = hn::Mul(lo, hn::ApproximateReciprocal(hn::Max(hi, hn::Set(d, 1e-30f))));
  const V s = hn::Mul(t, hn::NegMulAdd(t, hn::Set(d, static_cast<float>(0.273 * kPerRad)),
                                       hn::Set(d, static_cast<float>((M_PI / 4 + 0.273) * kPerRad))));
  const VI g = hn::Min(FloorNonNegative(di, s), hn::Set(di, kOctantLevels - 1));
  const auto above = hn::RebindMask(di, hn::Gt(lo, hn::Mul(hi, Lookup32(d, oct.upper, g))));
  const VI k = hn::IfThenElse(above, hn::Add(g, hn::Set(di, 1)), g);
  // The direction (cos k d, sin k d), (1, 1) / sqrt 2 on the diagonal.
  const auto diagonal = hn::RebindMask(d, hn::Eq(k, hn::Set(di, kOctantLevels)));
  const VI i = hn::And(k, hn::Set(di, kOctantLevels - 1));
  const V half = hn::Set(d, static_cast<float>(M_SQRT1_2));
  const V c = hn::IfThenElse(diagonal, half, Lookup32(d, oct.c, i));
  const V sn = hn::IfThenElse(diagonal, half, Lookup32(d, oct.s, i));
  o.ex = hn::CopySignToAbs(hn::IfThenElse(swap, sn, c), gx);
  o.ey = hn::CopySignToAbs(hn::IfThenElse(swap, c, sn), gy);
  // The octant unfolded: 64 - k past the diagonal, 128 - that for gx < 0,
  // 256 - that for gy < 0 (level 256 is level 0).
  VI level = hn::IfThenElse(hn::RebindMask(di, swap), hn::Sub(hn::Set(di, 64), k), k);
  level = hn::IfThenElse(hn::RebindMask(di, hn::Lt(gx, zero)), hn::Sub(hn::Set(di, 128), level), level);
  level = hn::IfThenElse(hn::RebindMask(di, hn::Lt(gy, zero)), hn::Sub(hn::Set(di, 256), level), level);
  o.level = hn::And(level, hn::Set(di, kOrientationLevels - 1));
  return o;
}

struct RowInput {
  const std::uint8_t* row = nullptr;  // pixel (0, v) of the image
  std::ptrdiff_t stride = 0;
  const float* depth = nullptr;  // pixel (0, v), null for constant Z
  std::ptrdiff_t depth_stride = 0;
  float y = 0, wv = 0, dwv_py = 0;  // the row's y and the window's v factors
  float iz = 0;                     // 1 / Z at constant depth
  float kx = 0, ky = 0;             // px and py times the filter's normalisation
  float u0 = 0, inv_px = 0, px = 0, py = 0;
  int bins = 0;
  const OctantLevels* octant = nullptr;  // the level search's table, octantLevels()
};

// The normalised gradient (px dI/du, py dI/dv) of pixels u .. u + Lanes(d)
// of the row, offset by (du_off, dv_off).
template <GradientFilter kFilter, class D>
HWY_INLINE void NormalisedGradient(D d, const RowInput& r, int u, int du_off, int dv_off, hn::Vec<D>& gx,
                                   hn::Vec<D>& gy) {
  hn::Vec<D> du, dv;
  GradientSums<kFilter>(d, r.row + static_cast<std::ptrdiff_t>(dv_off) * r.stride + u + du_off, r.stride, du, dv);
  gx = hn::Mul(du, hn::Set(d, r.kx));
  gy = hn::Mul(dv, hn::Set(d, r.ky));
}

// The 20 quantities of pixels u .. u + Lanes(d) (the table's columns, plus
// four zero pads), and their base bins; lanes before `skip` or where the
// gradient vanishes add nothing.
template <GradientFilter kFilter, bool kDepthMap, JacobianForm kForm, class D>
HWY_INLINE void PixelRows(D d, const RowInput& r, const float* wu, const float* dwu_px, int u, int skip, float* rows,
                          std::int32_t* base) {
  using V = hn::Vec<D>;
  const hn::RebindToSigned<D> di;
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  auto gradient = [&](int du_off, int dv_off, V& gx, V& gy) { NormalisedGradient<kFilter>(d, r, u, du_off, dv_off, gx, gy); };
  V gx, gy;
  gradient(0, 0, gx, gy);
  const PixelLevels<D> o = LevelsOf(d, *r.octant, gx, gy);
  const V m = o.m, ex = o.ex, ey = o.ey;
  auto keep = o.keep;
  if (skip > 0) keep = hn::AndNot(hn::FirstN(d, static_cast<std::size_t>(skip)), keep);
  // level bins / levels is exact in float: the same base and fraction as in double.
  const V tbar = hn::Mul(hn::Mul(hn::ConvertTo(d, o.level), hn::Set(d, static_cast<float>(r.bins))),
                         hn::Set(d, 1.0f / kOrientationLevels));
  const V base_bin = hn::Floor(tbar), f = hn::Sub(tbar, base_bin);
  hn::StoreU(hn::ConvertTo(di, base_bin), di, base);

  const V x = hn::Mul(hn::Iota(d, static_cast<float>(u) - r.u0), hn::Set(d, r.inv_px));
  const V y = hn::Set(d, r.y);
  V iz = hn::Set(d, r.iz), izx = zero, izy = zero;
  if constexpr (kDepthMap) {
    const float* z = r.depth + u;
    iz = hn::Div(one, hn::LoadU(d, z));
    const V half_px = hn::Set(d, 0.5f * r.px), half_py = hn::Set(d, 0.5f * r.py);
    izx = hn::Mul(hn::Sub(hn::Div(one, hn::LoadU(d, z + 1)), hn::Div(one, hn::LoadU(d, z - 1))), half_px);
    izy = hn::Mul(hn::Sub(hn::Div(one, hn::LoadU(d, z + r.depth_stride)), hn::Div(one, hn::LoadU(d, z - r.depth_stride))),
                  half_py);
  }
  // The flow's Jacobian (docs/derivation.md [flow-jacobian]), one 6-vector per entry.
  const V xy = hn::Mul(x, y), two = hn::Set(d, 2.0f);
  const V axx[6] = {hn::Neg(izx), zero, hn::MulAdd(x, izx, iz), y, hn::Mul(hn::Neg(two), x), zero};
  const V axy[6] = {hn::Neg(izy), zero, hn::Mul(x, izy), x, zero, one};
  const V ayx[6] = {zero, hn::Neg(izx), hn::Mul(y, izx), zero, hn::Neg(y), hn::Neg(one)};
  const V ayy[6] = {zero, hn::Neg(izy), hn::MulAdd(y, izy, iz), hn::Mul(two, y), hn::Neg(x), zero};
  const V exx = hn::Mul(ex, ex), eyy = hn::Mul(ey, ey), exy = hn::Mul(ex, ey);
  const V wu_v = hn::LoadU(d, wu + u);
  const V w = hn::IfThenElseZero(keep, hn::Mul(wu_v, hn::Set(d, r.wv)));
  const V wm = hn::Mul(w, m);

  V xs[6], rs[6];
  if constexpr (kForm == JacobianForm::kernel) {
    // [orientation-kernel-form]: x = m (c_k - w alpha), r = w m beta, with c_k
    // = cx Lx + cy Ly + w div(L) ([kernel-weight]).
    const V cx = hn::Mul(hn::LoadU(d, dwu_px + u), hn::Set(d, r.wv));
    const V cy = hn::Mul(wu_v, hn::Set(d, r.dwv_py));
    const V three = hn::Set(d, 3.0f);
    const V lx[6] = {hn::Neg(iz), zero, hn::Mul(x, iz), xy, hn::Neg(hn::MulAdd(x, x, one)), y};
    const V ly[6] = {zero, hn::Neg(iz), hn::Mul(y, iz), hn::MulAdd(y, y, one), hn::Neg(xy), hn::Neg(x)};
    const V div[6] = {hn::Neg(izx), hn::Neg(izy), hn::MulAdd(two, iz, hn::MulAdd(x, izx, hn::Mul(y, izy))),
                      hn::Mul(three, y), hn::Mul(hn::Neg(three), x), zero};
    const V mk = hn::IfThenElseZero(keep, m);
    for (int j = 0; j < 6; ++j) {
      const V alpha = hn::MulAdd(exx, axx[j], hn::MulAdd(exy, hn::Add(axy[j], ayx[j]), hn::Mul(eyy, ayy[j])));
      const V beta = hn::MulAdd(exx, axy[j], hn::MulSub(exy, hn::Sub(ayy[j], axx[j]), hn::Mul(eyy, ayx[j])));
      const V c = hn::MulAdd(cx, lx[j], hn::MulAdd(cy, ly[j], hn::Mul(w, div[j])));
      xs[j] = hn::Mul(mk, hn::NegMulAdd(w, alpha, c));
      rs[j] = hn::Mul(wm, beta);
    }
  } else {
    // [orientation-spline-form]: the Hessian from central differences of
    // the gradient, symmetrised.
    V gxu1, gyu1, gxu0, gyu0, gxv1, gyv1, gxv0, gyv0;
    gradient(1, 0, gxu1, gyu1);
    gradient(-1, 0, gxu0, gyu0);
    gradient(0, 1, gxv1, gyv1);
    gradient(0, -1, gxv0, gyv0);
    const V hxx = hn::Mul(hn::Sub(gxu1, gxu0), hn::Set(d, 0.5f * r.px));
    const V hyy = hn::Mul(hn::Sub(gyv1, gyv0), hn::Set(d, 0.5f * r.py));
    const V hxy = hn::MulAdd(hn::Sub(gxv1, gxv0), hn::Set(d, 0.25f * r.py), hn::Mul(hn::Sub(gyu1, gyu0), hn::Set(d, 0.25f * r.px)));
    const V hgx = hn::MulAdd(hxx, ex, hn::Mul(hxy, ey)), hgy = hn::MulAdd(hxy, ex, hn::Mul(hyy, ey));
    const V hpx = hn::MulSub(hxy, ex, hn::Mul(hxx, ey)), hpy = hn::MulSub(hyy, ex, hn::Mul(hxy, ey));
    const V lx[6] = {hn::Neg(iz), zero, hn::Mul(x, iz), xy, hn::Neg(hn::MulAdd(x, x, one)), y};
    const V ly[6] = {zero, hn::Neg(iz), hn::Mul(y, iz), hn::MulAdd(y, y, one), hn::Neg(xy), hn::Neg(x)};
    for (int j = 0; j < 6; ++j) {
      const V alpha = hn::MulAdd(exx, axx[j], hn::MulAdd(exy, hn::Add(axy[j], ayx[j]), hn::Mul(eyy, ayy[j])));
      const V beta = hn::MulAdd(exx, axy[j], hn::MulSub(exy, hn::Sub(ayy[j], axx[j]), hn::Mul(eyy, ayx[j])));
      xs[j] = hn::Neg(hn::Mul(w, hn::MulAdd(hgx, lx[j], hn::MulAdd(hgy, ly[j], hn::Mul(m, alpha)))));
      rs[j] = hn::Mul(w, hn::MulAdd(hpx, lx[j], hn::MulAdd(hpy, ly[j], hn::Mul(m, beta))));
    }
  }
  const hn::Vec<D> q0[8] = {wm, hn::Mul(wm, f), xs[0], xs[1], xs[2], xs[3], xs[4], xs[5]};
  const hn::Vec<D> q1[8] = {hn::Mul(f, xs[0]), hn::Mul(f, xs[1]), hn::Mul(f, xs[2]), hn::Mul(f, xs[3]),
                            hn::Mul(f, xs[4]), hn::Mul(f, xs[5]), rs[0], rs[1]};
  const hn::Vec<D> q2[8] = {rs[2], rs[3], rs[4], rs[5], zero, zero, zero, zero};
  StoreRows8<kPadded>(d, q0, rows);
  StoreRows8<kPadded>(d, q1, rows + 8);
  StoreRows8<kPadded>(d, q2, rows + 16);
}

// Adds each of n pixels' kPadded-float rows to the row of its base bin in a
// float table of kPadded floats per bin.
HWY_INLINE void AddRows(float* HWY_RESTRICT ftable, const float* HWY_RESTRICT rows, const std::int32_t* base, int n) {
  // 8 lanes at most: a row's 8-float blocks were stored one by one
  // (StoreRows8), and a wider load of two of them could not be forwarded
  // from those stores, so it would wait for them to reach the cache.
  const RowTag d;
  constexpr int kStep = static_cast<int>(hn::MaxLanes(RowTag()));
  static_assert(kPadded % kStep == 0);
  HWY_UNROLL(8)
  for (int j = 0; j < n; ++j) {
    float* row = ftable + base[j] * kPadded;
    for (int c = 0; c < kPadded; c += kStep)
      hn::StoreU(hn::Add(hn::LoadU(d, row + c), hn::LoadU(d, rows + j * kPadded + c)), d, row + c);
  }
}

RowInput rowInputFor(const OrientationPassInput& in, GradientFilter filter) {
  const Intrinsics& cam = in.camera;
  RowInput r;
  r.stride = in.image.stride;
  r.depth_stride = in.depth.stride;
  r.iz = static_cast<float>(1.0 / in.depth.constant_z);
  r.kx = static_cast<float>(cam.px) * gradientScale(filter);
  r.ky = static_cast<float>(cam.py) * gradientScale(filter);
  r.u0 = static_cast<float>(cam.u0);
  r.inv_px = static_cast<float>(1.0 / cam.px);
  r.px = static_cast<float>(cam.px);
  r.py = static_cast<float>(cam.py);
  r.bins = in.bins;
  r.octant = &octantLevels();
  return r;
}

// Every window on its own: the spline form, depth maps, and layouts the
// level pass below does not take.
template <GradientFilter kFilter, bool kDepthMap, JacobianForm kForm>
void WindowPass(const OrientationPassInput& in, double* table, float* scratch) {
  const RowTag d;
  const hn::CappedTag<float, 1> d1;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const Intrinsics& cam = in.camera;
  HWY_ALIGN float rows[kPadded * kMaxLanes];
  HWY_ALIGN float ftable[kMaxBins * kPadded];
  std::int32_t base[kMaxLanes];
  // The current window's u factors in float, indexed by u (one vector of slack).
  float* wu = scratch;
  float* dwu_px = scratch + in.image.width + kMaxLanes;
  RowInput r = rowInputFor(in, kFilter);
  for (int k = 0; k < in.window_count; ++k) {
    const Window& win = in.windows[k];
    double* t = table + static_cast<std::size_t>(k) * in.bins * kOrientationColumns;
    std::fill(ftable, ftable + in.bins * kPadded, 0.0f);
    std::fill(wu, wu + in.image.width + kMaxLanes, 0.0f);
    std::fill(dwu_px, dwu_px + in.image.width + kMaxLanes, 0.0f);
    for (int u = win.u_begin; u < win.u_end; ++u) {
      wu[u] = static_cast<float>(win.wu[u - win.u_begin]);
      dwu_px[u] = static_cast<float>(win.dwu[u - win.u_begin] * cam.px);
    }
    int visits = 0;
    auto flush = [&] {
      for (int b = 0; b < in.bins; ++b)
        for (int c = 0; c < kOrientationColumns; ++c) t[b * kOrientationColumns + c] += ftable[b * kPadded + c];
      std::fill(ftable, ftable + in.bins * kPadded, 0.0f);
      visits = 0;
    };
    const int width = win.u_end - win.u_begin;
    for (int v = win.v_begin; v < win.v_end; ++v) {
      r.row = in.image.data + static_cast<std::ptrdiff_t>(v) * in.image.stride;
      if constexpr (kDepthMap) r.depth = in.depth.data + static_cast<std::ptrdiff_t>(v) * in.depth.stride;
      r.y = static_cast<float>((v - cam.v0) / cam.py);
      r.wv = static_cast<float>(win.wv[v - win.v_begin]);
      r.dwv_py = static_cast<float>(win.dwv[v - win.v_begin] * cam.py);
      if (width >= lanes) {
        // The last block is shifted back to end at u_end; its first lanes add nothing.
        for (int u = win.u_begin; u < win.u_end; u += lanes) {
          const int start = std::min(u, win.u_end - lanes);
          PixelRows<kFilter, kDepthMap, kForm>(d, r, wu, dwu_px, start, u - start, rows, base);
          AddRows(ftable, rows, base, lanes);
        }
      } else {
        for (int u = win.u_begin; u < win.u_end; ++u) {
          PixelRows<kFilter, kDepthMap, kForm>(d1, r, wu, dwu_px, u, 0, rows, base);
          AddRows(ftable, rows, base, 1);
        }
      }
      visits += width;
      if (visits >= kFlushPixels) flush();
    }
    flush();
  }
}

// Calls at(tag, u) on blocks of pixels covering [u_first, u_last): whole
// vectors of up to 16 lanes, the last one shifted back to end at u_last (so
// it rewrites what the one before it wrote; `at` must store only), or single
// lanes when the range is narrower than a vector.
using WideTag = hn::CappedTag<float, 16>;
template <class At>
HWY_INLINE void EachRowBlock(int u_first, int u_last, At&& at) {
  const WideTag d;
  const hn::CappedTag<float, 1> d1;
  constexpr int kLanes = static_cast<int>(hn::MaxLanes(WideTag()));
  if (u_last - u_first >= kLanes) {
    for (int u = u_first; u < u_last; u += kLanes) at(d, std::min(u, u_last - kLanes));
  } else {
    for (int u = u_first; u < u_last; ++u) at(d1, u);
  }
}

// The normalised gradient of pixels [u_first, u_last) of the row into gx and
// gy (indexed by u): the only part of the level pass that depends on the
// filter, so that the rest is compiled once.
template <GradientFilter kFilter>
void RowGradients(const RowInput& r, int u_first, int u_last, float* gx, float* gy) {
  EachRowBlock(u_first, u_last, [&](auto tag, int u) {
    hn::Vec<decltype(tag)> x, y;
    NormalisedGradient<kFilter>(tag, r, u, 0, 0, x, y);
    hn::StoreU(x, tag, gx + u);
    hn::StoreU(y, tag, gy + u);
  });
}

// The level pass (docs/derivation.md [orientation-level-moments]): the
// kernel form at constant depth. With the angle taken by its level, every
// factor of [orientation-kernel-form] that depends on the direction is a
// constant of the level, so a pixel adds to its level's row of the window's
// table 8 sums that do not: M (F1(u) W1(v) + F2(u) W2(v)), lane-wise, with
// a = wu, b = px dwu, x per column, wv, g = py dwv, y per row, and M = m in
// lanes 0-6, q = m (ex x + ey y) in lane 7:
//   F1 = [a, b, a, b x, b x, b (1 + x^2), b, a]
//   F2 = [0, 0, 0, a, a, a x, a x, 0]
//   W1 = [wv, -wv/Z, -g/Z, wv/Z, wv y, -wv, wv y, wv]
//   W2 = [0, 0, 0, (g y + wv)/Z, g (1 + y^2) + 2 wv y, -(g y + 2 wv), -g, 0].
// The level's bin, fraction and direction apply once per level when the
// window ends (FinishLevels). Bands of kLevelBand rows go by once: each
// row's levels, m and q are computed once, and each group of windows sharing
// their columns walks the band in blocks of columns whose F1, F2 stay in
// registers (the intensity pass's chained walk, chained_walk-inl.h, with a
// weight per pixel), each pixel adding to every window of the group that
// holds its row. A window's sums depend on nothing but the window: its rows in order,
// its columns' parity and its own flush schedule.
static_assert(kLevelRow == kWalkRowFloats && kMaxActive == kWalkSlots && kOrientationLevels == kWalkLevels &&
              kLevelCopies == kWalkCopies);

// What one band of rows holds for the blocks: per row the table offset, m
// and q of every column (rows `stride` apart), and of one chunk of a group's
// windows the slots holding the row (masks) and their weights.
struct Band {
  const std::int32_t* at;
  const float *m, *q;
  std::size_t stride;
  int rows;
  const std::uint8_t* masks;
  const float* weights;  // kMaxActive * 2 * kLevelRow per row
};

// The chained walk's pixels (chained_walk-inl.h) of a band from column u: a
// pixel's row is at its offset `at` in a table copy (its level's row),
// weighted by M = m in lanes 0-6 and q in lane 7.
struct OrientationPixels {
  static constexpr bool kFlatRuns = false;  // the walk merges flat rows of unweighted pixels only
  struct Row {
    static constexpr bool kWeighted = true;
    const std::int32_t* HWY_RESTRICT at;
    const float* HWY_RESTRICT m;
    const float* HWY_RESTRICT q;
    const hn::Mask<RowTag> (&lane7)[kWalkParts];
    std::size_t offset(int c) const { return static_cast<std::size_t>(at[c]); }
    void weight(int c, WalkVec (&M)[kWalkParts]) const {
      const RowTag d;
      const WalkVec mm = hn::Set(d, m[c]), qq = hn::Set(d, q[c]);
      for (int p = 0; p < kWalkParts; ++p) M[p] = hn::IfThenElse(lane7[p], qq, mm);
    }
  };
  const Band& b;
  int u;
  const hn::Mask<RowTag> (&lane7)[kWalkParts];
  Row row(int r) const {
    const std::size_t o = r * b.stride + u;
    return {b.at + o, b.m + o, b.q + o, lane7};
  }
};

// kCB columns from column u over the band's rows.
template <int kCB>
HWY_NOINLINE void LevelBlock(const Band& b, const float* HWY_RESTRICT factors, int u,
                             float* const (&tables)[kMaxActive]) {
  const RowTag d;
  constexpr int kL = static_cast<int>(hn::MaxLanes(d));
  hn::Mask<RowTag> lane7[kWalkParts];
  for (int p = 0; p < kWalkParts; ++p)
    lane7[p] = hn::Eq(hn::Iota(d, static_cast<float>(p * kL)), hn::Set(d, static_cast<float>(kLevelRow - 1)));
  WalkBlock<kCB>(OrientationPixels{b, u, lane7}, b.rows, b.masks, b.weights, factors, u, tables);
}

// A window's float tables into its double sums (overwritten on the first
// flush), and cleared.
void FlushLevels(float* HWY_RESTRICT copies, double* HWY_RESTRICT sums, bool first) {
  for (std::size_t i = 0; i < kLevelFloats; ++i) {
    float c = copies[i];
    for (int k = 1; k < kLevelCopies; ++k) c += copies[k * kLevelFloats + i];
    const double v = static_cast<double>(c);
    sums[i] = first ? v : sums[i] + v;
  }
  std::fill(copies, copies + kLevelCopies * kLevelFloats, 0.0f);
}

// Ends a window: its level rows onto its bins (docs/derivation.md
// [orientation-level-moments]). Levels map to bins in increasing runs; per
// bin, the sums of its run's rows and f-weighted rows, and of lane 7 times
// the levels' (ex, ey, f ex, f ey), then the 20 columns of
// orientation_pass.hpp's layout.
void FinishLevels(int bins, const float* HWY_RESTRICT copies, const double* HWY_RESTRICT sums, bool flushed,
                  double* HWY_RESTRICT table) {
  const hn::CappedTag<double, 4> dd;
  const hn::Rebind<float, decltype(dd)> df;
  const hn::CappedTag<double, 2> d2;
  using VD = hn::Vec<decltype(dd)>;
  using V2 = hn::Vec<decltype(d2)>;
  constexpr int kN = static_cast<int>(hn::MaxLanes(dd));
  constexpr int kParts = kLevelRow / kN;
  constexpr int kN2 = static_cast<int>(hn::MaxLanes(d2));
  constexpr int kParts2 = 2 / kN2;
  const double* directions = orientationLevelDirections();
  HWY_ALIGN double a[kLevelRow], fa[kLevelRow], e[4];
  int l = 0;
  for (int b = 0; b < bins; ++b) {
    VD A[kParts], FA[kParts];
    for (int p = 0; p < kParts; ++p) A[p] = FA[p] = hn::Zero(dd);
    // Lane 7 times the levels' (ex, ey), then times f as well.
    V2 E[kParts2], FE[kParts2];
    for (int p = 0; p < kParts2; ++p) E[p] = FE[p] = hn::Zero(d2);
    for (; l < kOrientationLevels && l * bins < (b + 1) * kOrientationLevels; ++l) {
      const double f = static_cast<double>(l * bins - b * kOrientationLevels) / kOrientationLevels;
      const VD fv = hn::Set(dd, f);
      const float* c = copies + static_cast<std::size_t>(l) * kLevelRow;
      const double* sum = sums + static_cast<std::size_t>(l) * kLevelRow;
      for (int p = 0; p < kParts; ++p) {
        auto copy = hn::LoadU(df, c + p * kN);
        for (int k = 1; k < kLevelCopies; ++k) copy = hn::Add(copy, hn::LoadU(df, c + k * kLevelFloats + p * kN));
        VD row = hn::PromoteTo(dd, copy);
        if (flushed) row = hn::Add(row, hn::LoadU(dd, sum + p * kN));
        A[p] = hn::Add(A[p], row);
        FA[p] = hn::MulAdd(fv, row, FA[p]);
      }
      // Lane 7 alone, in the same operations as its vector lane.
      float copy7 = c[kLevelRow - 1];
      for (int k = 1; k < kLevelCopies; ++k) copy7 += c[k * kLevelFloats + kLevelRow - 1];
      double s7 = static_cast<double>(copy7);
      if (flushed) s7 += sum[kLevelRow - 1];
      const V2 sv = hn::Set(d2, s7), fsv = hn::Set(d2, f * s7);
      for (int p = 0; p < kParts2; ++p) {
        const V2 dir = hn::LoadU(d2, directions + 2 * l + p * kN2);
        E[p] = hn::MulAdd(sv, dir, E[p]);
        FE[p] = hn::MulAdd(fsv, dir, FE[p]);
      }
    }
    for (int p = 0; p < kParts; ++p) {
      hn::Store(A[p], dd, a + p * kN);
      hn::Store(FA[p], dd, fa + p * kN);
    }
    for (int p = 0; p < kParts2; ++p) {
      hn::Store(E[p], d2, e + p * kN2);
      hn::Store(FE[p], d2, e + 2 + p * kN2);
    }
    double* t = table + static_cast<std::size_t>(b) * kOrientationColumns;
    t[0] += a[0];
    t[1] += fa[0];
    const double x[6] = {a[1], a[2], a[3], a[4] - e[1], a[5] + e[0], a[6]};
    const double y[6] = {fa[1], fa[2], fa[3], fa[4] - e[3], fa[5] + e[2], fa[6]};
    for (int j = 0; j < 6; ++j) {
      t[2 + j] += x[j];
      t[8 + j] += y[j];
    }
    t[17] += e[0];
    t[18] += e[1];
    t[19] += a[0];
  }
}

void LevelPass(const OrientationPassInput& in, double* table, float* scratch) {
  const Intrinsics& cam = in.camera;
  const int n = in.window_count, bins = in.bins;
  const LevelScratch s = carveLevels(in, scratch);
  const std::size_t stride = levelColumnFloats(in);
  RowInput r = rowInputFor(in, in.gradient);
  void (*row_gradients)(const RowInput&, int, int, float*, float*) =
      in.gradient == GradientFilter::central ? RowGradients<GradientFilter::central>
      : in.gradient == GradientFilter::sobel ? RowGradients<GradientFilter::sobel>
                                             : RowGradients<GradientFilter::visp7>;
  const double iz = 1.0 / in.depth.constant_z;

  // Groups of windows with the same columns, their members in order; the
  // leader's F1, F2 per column.
  int members[kMaxLevelWindows], first[kMaxLevelWindows + 1], group_count = 0;
  {
    int leader[kMaxLevelWindows], leaders[kMaxLevelWindows];
    for (int k = 0; k < n; ++k) {
      leader[k] = -1;
      const Window& w = in.windows[k];
      if (w.u_end <= w.u_begin || w.v_end <= w.v_begin) continue;
      for (int g = 0; g < group_count && leader[k] < 0; ++g)
        if (sameColumns(in.windows[leaders[g]], w)) leader[k] = g;
      if (leader[k] >= 0) continue;
      leader[k] = group_count;
      leaders[group_count++] = k;
      float* out = s.factors + static_cast<std::size_t>(s.offset[k]) * 2 * kLevelRow;
      for (int i = 0; i < w.u_end - w.u_begin; ++i) {
        const double a = w.wu[i], b = w.dwu[i] * cam.px, x = (w.u_begin + i - cam.u0) / cam.px;
        const double f1[kLevelRow] = {a, b, a, b * x, b * x, b * (1 + x * x), b, a};
        const double f2[kLevelRow] = {0, 0, 0, a, a, a * x, a * x, 0};
        for (int j = 0; j < kLevelRow; ++j) {
          out[i * 2 * kLevelRow + j] = static_cast<float>(f1[j]);
          out[i * 2 * kLevelRow + kLevelRow + j] = static_cast<float>(f2[j]);
        }
      }
    }
    int at = 0;
    for (int g = 0; g < group_count; ++g) {
      first[g] = at;
      for (int k = 0; k < n; ++k)
        if (leader[k] == g) members[at++] = k;
    }
    first[group_count] = at;
  }
  if (group_count == 0) return;
  int v_first = in.image.height, v_last = 0, u_first = in.image.width, u_last = 0;
  for (int i = 0; i < first[group_count]; ++i) {
    const Window& w = in.windows[members[i]];
    v_first = std::min(v_first, w.v_begin);
    v_last = std::max(v_last, w.v_end);
    u_first = std::min(u_first, w.u_begin);
    u_last = std::max(u_last, w.u_end);
  }
  int visits[kMaxLevelWindows] = {};
  bool flushed[kMaxLevelWindows] = {};
  for (float* a : {s.gx, s.gy}) std::fill(a, a + stride, 0.0f);
  for (int u = 0; u < in.image.width; ++u) s.x[u] = static_cast<float>((u - cam.u0) / cam.px);

  HWY_ALIGN float weights[kLevelBand * kMaxActive * 2 * kLevelRow];
  // Per row of a band, W1 = wv K0 + g K1 and W2 = wv K2 + g K3 with the
  // row's constants K (the W1, W2 above split by wv and
  // g = py dwv).
  HWY_ALIGN float row_constants[kLevelBand * 4 * kLevelRow];
  std::uint8_t masks[kLevelBand];
  const RowTag dr;
  constexpr int kRL = static_cast<int>(hn::MaxLanes(dr));
  for (int band = v_first / kLevelBand; band * kLevelBand < v_last; ++band) {
    const int r0 = std::max(band * kLevelBand, v_first), r1 = std::min((band + 1) * kLevelBand, v_last);
    for (int v = r0; v < r1; ++v) {
      const double y = (v - cam.v0) / cam.py;
      const double k[4][kLevelRow] = {{1, -iz, 0, iz, y, -1, y, 1},
                                      {0, 0, -iz, 0, 0, 0, 0, 0},
                                      {0, 0, 0, iz, 2 * y, -2, 0, 0},
                                      {0, 0, 0, y * iz, 1 + y * y, -y, -1, 0}};
      float* out = row_constants + (v - r0) * 4 * kLevelRow;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < kLevelRow; ++j) out[i * kLevelRow + j] = static_cast<float>(k[i][j]);
    }
    // The band's levels, m and q, once.
    for (int v = r0; v < r1; ++v) {
      r.row = in.image.data + static_cast<std::ptrdiff_t>(v) * in.image.stride;
      r.y = static_cast<float>((v - cam.v0) / cam.py);
      row_gradients(r, u_first, u_last, s.gx, s.gy);
      const std::size_t o = (v - r0) * stride;
      EachRowBlock(u_first, u_last, [&](auto tag, int u) {
        const hn::RebindToSigned<decltype(tag)> ti;
        const PixelLevels<decltype(tag)> px =
            LevelsOf(tag, *r.octant, hn::LoadU(tag, s.gx + u), hn::LoadU(tag, s.gy + u));
        hn::StoreU(px.m, tag, s.m + o + u);
        // q = m (e_l . p); the pixel's row in a table copy, its level's.
        hn::StoreU(hn::Mul(px.m, hn::MulAdd(px.ex, hn::LoadU(tag, s.x + u), hn::Mul(px.ey, hn::Set(tag, r.y)))), tag,
                   s.q + o + u);
        hn::StoreU(hn::ShiftLeft<kLevelRowLog2>(px.level), ti, s.at + o + u);
      });
    }
    const Band bd{s.at, s.m, s.q, stride, r1 - r0, masks, weights};
    for (int g = 0; g < group_count; ++g) {
      const Window& lw = in.windows[members[first[g]]];
      const float* factors = s.factors + static_cast<std::size_t>(s.offset[members[first[g]]]) * 2 * kLevelRow;
      // The group's windows meeting the band, kMaxActive at a time.
      int chunk[kMaxActive], count = 0;
      auto walk = [&] {
        float* tables[kMaxActive] = {};
        for (int i = 0; i < count; ++i) tables[i] = s.tables + static_cast<std::size_t>(chunk[i]) * kLevelCopies * kLevelFloats;
        bool any = false;
        for (int v = r0; v < r1; ++v) {
          std::uint8_t mask = 0;
          float* wr = weights + (v - r0) * kMaxActive * 2 * kLevelRow;
          for (int i = 0; i < count; ++i) {
            const Window& win = in.windows[chunk[i]];
            if (v < win.v_begin || v >= win.v_end) continue;
            mask |= static_cast<std::uint8_t>(1 << i);
            const auto wv = hn::Set(dr, static_cast<float>(win.wv[v - win.v_begin]));
            const auto gv = hn::Set(dr, static_cast<float>(win.dwv[v - win.v_begin] * cam.py));
            const float* k = row_constants + (v - r0) * 4 * kLevelRow;
            for (int p = 0; p < kLevelRow; p += kRL) {
              hn::Store(hn::MulAdd(wv, hn::Load(dr, k + p), hn::Mul(gv, hn::Load(dr, k + kLevelRow + p))), dr,
                        wr + i * 2 * kLevelRow + p);
              hn::Store(
                  hn::MulAdd(wv, hn::Load(dr, k + 2 * kLevelRow + p), hn::Mul(gv, hn::Load(dr, k + 3 * kLevelRow + p))),
                  dr, wr + i * 2 * kLevelRow + kLevelRow + p);
            }
          }
          masks[v - r0] = mask;
          any = any || mask != 0;
        }
        if (any) {
          int u = lw.u_begin;
          for (; u + kWalkColumns <= lw.u_end; u += kWalkColumns)
            LevelBlock<kWalkColumns>(bd, factors + static_cast<std::size_t>(u - lw.u_begin) * 2 * kLevelRow, u, tables);
          for (; u < lw.u_end; ++u)
            LevelBlock<1>(bd, factors + static_cast<std::size_t>(u - lw.u_begin) * 2 * kLevelRow, u, tables);
        }
        count = 0;
      };
      for (int i = first[g]; i < first[g + 1]; ++i) {
        const int k = members[i];
        const Window& win = in.windows[k];
        if (win.v_end <= r0 || win.v_begin >= r1) continue;
        // A window's tables are cleared in the band where it starts.
        if (win.v_begin >= r0)
          std::fill(s.tables + static_cast<std::size_t>(k) * kLevelCopies * kLevelFloats,
                    s.tables + static_cast<std::size_t>(k + 1) * kLevelCopies * kLevelFloats, 0.0f);
        chunk[count++] = k;
        if (count == kMaxActive) walk();
      }
      if (count > 0) walk();
    }
    // Flushes and ends, on each window's own schedule.
    for (int i = 0; i < first[group_count]; ++i) {
      const int k = members[i];
      const Window& win = in.windows[k];
      if (win.v_end <= r0 || win.v_begin >= r1) continue;
      float* copies = s.tables + static_cast<std::size_t>(k) * kLevelCopies * kLevelFloats;
      double* sums = s.sums + static_cast<std::size_t>(k) * kLevelFloats;
      const int width = win.u_end - win.u_begin;
      visits[k] += (std::min(r1, win.v_end) - std::max(r0, win.v_begin)) * width;
      if (win.v_end <= r1) {
        FinishLevels(bins, copies, sums, flushed[k], table + static_cast<std::size_t>(k) * bins * kOrientationColumns);
      } else if (visits[k] + (std::min(r1 + kLevelBand, win.v_end) - r1) * width > kLevelFlushVisits) {
        FlushLevels(copies, sums, !flushed[k]);
        flushed[k] = true;
        visits[k] = 0;
      }
    }
  }
}

void OrientationPassTarget(const OrientationPassInput& in, double* table, float* scratch) {
  std::fill(table, table + orientationTableSize(in), 0.0);
  const bool depth_map = in.depth.data != nullptr;
  const bool separable = !depth_map && in.form == JacobianForm::kernel && in.window_count <= kMaxLevelWindows;
  auto run = [&](auto filter, auto form) {
    constexpr GradientFilter kFilter = decltype(filter)::value;
    constexpr JacobianForm kForm = decltype(form)::value;
    if (separable)
      LevelPass(in, table, scratch);
    else if (depth_map)
      WindowPass<kFilter, true, kForm>(in, table, scratch);
    else
      WindowPass<kFilter, false, kForm>(in, table, scratch);
  };
  auto withFilter = [&](auto form) {
    switch (in.gradient) {
      case GradientFilter::central:
        run(std::integral_constant<GradientFilter, GradientFilter::central>(), form);
        break;
      case GradientFilter::sobel:
        run(std::integral_constant<GradientFilter, GradientFilter::sobel>(), form);
        break;
      case GradientFilter::visp7:
        run(std::integral_constant<GradientFilter, GradientFilter::visp7>(), form);
        break;
    }
  };
  if (in.form == JacobianForm::kernel)
    withFilter(std::integral_constant<JacobianForm, JacobianForm::kernel>());
  else
    withFilter(std::integral_constant<JacobianForm, JacobianForm::spline>());
}

}  // namespace histvs::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace histvs::kernels {

HWY_EXPORT(OrientationPassTarget);

std::size_t orientationScratchFloats(const OrientationPassInput& in) {
  return std::max(orientation_simd::windowScratchFloats(in), orientation_simd::levelScratchFloats(in));
}

void orientationPass(const OrientationPassInput& in, double* table, float* scratch) {
  if (in.float_image || in.bins > orientation_simd::kMaxBins) {
    orientationPassScalar(in, table);
    return;
  }
  HWY_DYNAMIC_DISPATCH(OrientationPassTarget)(in, table, scratch);
}

}  // namespace histvs::kernels
#endif  // HWY_ONCE
