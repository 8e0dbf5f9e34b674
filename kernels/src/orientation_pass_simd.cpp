// Vectorised gradient-orientation histogram pass, compiled once per Highway
// target by foreach_target.h. Two walks:
// - Separable (the kernel form at constant depth, the default): rows go by
//   once; each row's gradient orientations are computed once, and each group
//   of windows sharing their columns adds the row's pixels once to a row
//   table, which every window of the group holding the row adds, scaled by
//   its v factors (docs/derivation.md [orientation-separable]).
// - Window by window (the spline form, depth maps): per window and window
//   row, vectors of pixels compute the gradient, its magnitude and angle,
//   the flow-Jacobian terms and the window's kernel weights
//   ([orientation-kernel-form], [orientation-spline-form]).
// Either way transposes make a pixel's quantities one row (16 floats in the
// separable walk, 20 padded to 24 in the other), added to its base bin's row
// of a float table, flushed into the double table every few rows so that
// float sums stay short.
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
constexpr int kFlushPixels = 2048;     // pixel visits between flushes into double
constexpr int kMaxLanes = 8;
// Windows the separable pass takes in one call (a 16 x 16 grid); more go
// one by one.
constexpr int kMaxSeparableWindows = 256;

// A window's width rounded up to whole vectors of every target.
inline int paddedWidth(const Window& w) {
  return (std::max(w.u_end - w.u_begin, 0) + kMaxLanes - 1) / kMaxLanes * kMaxLanes;
}

inline std::size_t windowScratchFloats(const OrientationPassInput& in) {
  return 2 * (static_cast<std::size_t>(std::max(in.image.width, 0)) + kMaxLanes);
}

// The separable pass's scratch: per image column the row's gradient, m,
// m ey^2, m ex ey, fraction and base bin; per window (used for group leaders) its u
// factors wu and px dwu, padded; per window its float table.
struct SeparableScratch {
  float *gx, *gy, *m, *meyy, *mexy, *f, *base, *wu, *dwu, *tables;
  int offset[kMaxSeparableWindows];  // of a window's u factors in wu and dwu
};

inline std::size_t separableColumnFloats(const OrientationPassInput& in) {
  return static_cast<std::size_t>(std::max(in.image.width, 0)) + kMaxLanes;
}

inline std::size_t separableScratchFloats(const OrientationPassInput& in) {
  if (in.window_count > kMaxSeparableWindows) return 0;
  std::size_t factors = 0;
  for (int k = 0; k < in.window_count; ++k) factors += static_cast<std::size_t>(paddedWidth(in.windows[k]));
  return 7 * separableColumnFloats(in) + 2 * factors +
         static_cast<std::size_t>(in.window_count) * static_cast<std::size_t>(std::max(in.bins, 0)) * kPadded;
}

inline SeparableScratch carveSeparable(const OrientationPassInput& in, float* scratch) {
  const std::size_t column = separableColumnFloats(in);
  SeparableScratch s;
  s.gx = scratch;
  s.gy = s.gx + column;
  s.m = s.gy + column;
  s.meyy = s.m + column;
  s.mexy = s.meyy + column;
  s.f = s.mexy + column;
  s.base = s.f + column;
  int factors = 0;
  for (int k = 0; k < in.window_count; ++k) {
    s.offset[k] = factors;
    factors += paddedWidth(in.windows[k]);
  }
  s.wu = s.base + column;
  s.dwu = s.wu + factors;
  s.tables = s.dwu + factors;
  return s;
}
}  // namespace histvs::kernels::orientation_simd
#endif  // HISTVS_KERNELS_ORIENTATION_PASS_SIMD_SHARED_

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "orientation_pass_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep
#include <hwy/highway.h>

#include "simd_common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace histvs::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using namespace histvs::kernels::orientation_simd;

// A division and a square root per vector were most of the orientations'
// cost (docs/multicue.md "Cost"): the hardware estimates of 1/x and
// 1/sqrt(x) (12 bits or better) and one Newton step replace them. Highway's
// scalar and emulated targets estimate 1/sqrt(x) far more coarsely, so they
// keep the exact operations.
constexpr bool kExactDivision = HWY_TARGET == HWY_SCALAR || HWY_TARGET == HWY_EMU128;

template <class D, class V = hn::Vec<D>>
HWY_INLINE V Reciprocal(D d, V x) {
  if constexpr (kExactDivision) return hn::Div(hn::Set(d, 1.0f), x);
  const V r = hn::ApproximateReciprocal(x);
  return hn::Mul(r, hn::NegMulAdd(x, r, hn::Set(d, 2.0f)));
}

template <class D, class V = hn::Vec<D>>
HWY_INLINE V ReciprocalSqrt(D d, V x) {
  if constexpr (kExactDivision) return hn::Div(hn::Set(d, 1.0f), hn::Sqrt(x));
  const V r = hn::ApproximateReciprocalSqrt(x);
  return hn::Mul(r, hn::NegMulAdd(hn::Mul(hn::Set(d, 0.5f), x), hn::Mul(r, r), hn::Set(d, 1.5f)));
}

// atan(t) for t in [0, 1]: t P(t^2), P of degree 7 fitted to near-minimax
// (Lawson's iteration); at most 1.3e-7 from atan in float, against the
// 1e-4 bin of the snap to bin edges.
template <class D, class V = hn::Vec<D>>
HWY_INLINE V AtanUnit(D d, V t) {
  const V z = hn::Mul(t, t);
  V p = hn::Set(d, -0.004054549150168896f);
  p = hn::MulAdd(p, z, hn::Set(d, 0.021862896159291267f));
  p = hn::MulAdd(p, z, hn::Set(d, -0.05591224133968353f));
  p = hn::MulAdd(p, z, hn::Set(d, 0.09642191231250763f));
  p = hn::MulAdd(p, z, hn::Set(d, -0.1390862762928009f));
  p = hn::MulAdd(p, z, hn::Set(d, 0.19946564733982086f));
  p = hn::MulAdd(p, z, hn::Set(d, -0.33329859375953674f));
  p = hn::MulAdd(p, z, hn::Set(d, 0.9999993443489075f));
  return hn::Mul(t, p);
}

// atan2(y, x) in (-pi, pi] from atan on [0, 1]: the octant of (x, y)
// folded onto the first, then unfolded.
template <class D, class V = hn::Vec<D>>
HWY_INLINE V Atan2(D d, V y, V x) {
  const V ax = hn::Abs(x), ay = hn::Abs(y);
  const V hi = hn::Max(ax, ay), lo = hn::Min(ax, ay);
  const auto nonzero = hn::Gt(hi, hn::Zero(d));
  // lo <= hi, so the ratio stays at most 1 but for the estimate's rounding.
  V t = AtanUnit(
      d, hn::IfThenElseZero(nonzero, hn::Min(hn::Mul(lo, Reciprocal(d, hn::IfThenElse(nonzero, hi, hn::Set(d, 1.0f)))),
                                             hn::Set(d, 1.0f))));
  t = hn::IfThenElse(hn::Gt(ay, ax), hn::Sub(hn::Set(d, static_cast<float>(M_PI / 2)), t), t);
  t = hn::IfThenElse(hn::Lt(x, hn::Zero(d)), hn::Sub(hn::Set(d, static_cast<float>(M_PI)), t), t);
  return hn::IfThenElse(hn::Lt(y, hn::Zero(d)), hn::Neg(t), t);
}

// A vector of pixels' gradient magnitude m, unit direction (ex, ey) and
// angle, as base bin (a float) and fraction (docs/derivation.md
// [orientation-histogram]); m, ex and ey are zero where the gradient vanishes.
template <class D>
struct Orientation {
  hn::Vec<D> m, ex, ey, base, f;
  hn::Mask<D> keep;
};

template <class D>
HWY_INLINE Orientation<D> OrientationOf(D d, hn::Vec<D> gx, hn::Vec<D> gy, float a, int bins) {
  using V = hn::Vec<D>;
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  Orientation<D> o;
  // m = m^2 / m, from 1/m.
  const V m2 = hn::MulAdd(gx, gx, hn::Mul(gy, gy));
  o.keep = hn::Gt(m2, zero);
  const V inv_m = hn::IfThenElseZero(o.keep, ReciprocalSqrt(d, hn::IfThenElse(o.keep, m2, one)));
  o.m = hn::Mul(m2, inv_m);
  o.ex = hn::Mul(gx, inv_m);
  o.ey = hn::Mul(gy, inv_m);
  const V nbins = hn::Set(d, static_cast<float>(bins));
  V tbar = hn::Mul(Atan2(d, gy, gx), hn::Set(d, a));
  const V edge = hn::Round(tbar);
  tbar = hn::IfThenElse(hn::Lt(hn::Abs(hn::Sub(tbar, edge)), hn::Set(d, static_cast<float>(kOrientationSnap))), edge,
                        tbar);
  tbar = hn::IfThenElse(hn::Lt(tbar, zero), hn::Add(tbar, nbins), tbar);
  V fl = hn::Floor(tbar);
  const auto wrap = hn::Ge(fl, nbins);
  o.base = hn::IfThenElseZero(hn::Not(wrap), fl);
  o.f = hn::Sub(hn::IfThenElseZero(hn::Not(wrap), tbar), o.base);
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
  float u0 = 0, inv_px = 0, px = 0, py = 0, a = 0;
  int bins = 0;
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
  const Orientation<D> o = OrientationOf(d, gx, gy, r.a, r.bins);
  const V m = o.m, ex = o.ex, ey = o.ey, f = o.f;
  auto keep = o.keep;
  if (skip > 0) keep = hn::AndNot(hn::FirstN(d, static_cast<std::size_t>(skip)), keep);
  hn::StoreU(hn::ConvertTo(di, o.base), di, base);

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

// Adds each of n pixels' kWidth-float rows to the row of its base bin in a
// float table of kWidth floats per bin; pixel j to copy j % kCopies of the
// table, copies kMaxBins * kWidth floats apart.
template <int kCopies = 1, int kWidth = kPadded>
HWY_INLINE void AddRows(float* HWY_RESTRICT ftable, const float* HWY_RESTRICT rows, const std::int32_t* base, int n) {
  // 8 lanes at most: a row's 8-float blocks were stored one by one
  // (StoreRows8), and a wider load of two of them could not be forwarded
  // from those stores, so it would wait for them to reach the cache.
  const RowTag d;
  constexpr int kStep = static_cast<int>(hn::MaxLanes(RowTag()));
  static_assert(kWidth % kStep == 0);
  HWY_UNROLL(8)
  for (int j = 0; j < n; ++j) {
    float* row = ftable + (j % kCopies) * (kMaxBins * kWidth) + base[j] * kWidth;
    for (int c = 0; c < kWidth; c += kStep)
      hn::StoreU(hn::Add(hn::LoadU(d, row + c), hn::LoadU(d, rows + j * kWidth + c)), d, row + c);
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
  r.a = static_cast<float>(in.bins / (2 * M_PI));
  r.bins = in.bins;
  return r;
}

// Every window on its own: the spline form, depth maps, and layouts the
// separable pass below does not take.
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

// The separable pass (docs/derivation.md [orientation-separable]): the
// kernel form at constant depth. A pixel's quantities depend on the window
// only through w = wu wv, cx = px dwu wv and cy = py wu dwv, so with the v
// factors taken out they split into a part carried by wv and a part carried
// by py dwv, each a product of the pixel's (m, m ey^2, m ex ey, f), its x and
// the window's u factors. Rows go by once: each row's orientations are
// computed once, each group of windows with the same columns adds the row's
// pixels once to a row table (kRowFloats per bin, the layout below), and
// every window of the group that holds the row adds that table, scaled by its
// (wv, py dwv), to its own float table (kPadded floats per bin).
//
// Row table: the part carried by wv, then the two sums of the part carried
// by py dwv that are not A or B (q = wu m [0, -Zi, Zi y, 1 + y^2, -x y, -x]
// is A or its sum with x times a constant of the row):
//   0 A  1 B  2 X0  3 X2  4 X3  5 X4  6 X5  7 Y0
//   8 Y2  9 Y3  10 Y4  11 Y5  12 R3  13 R4  14 wu x m  15 f wu x m
// Window table: the first 14 the same (times wv), then the q part (times py dwv)
//   14 qX1  15 qX2  16 qX3  17 qX4  18 qX5  19 qY1  20 qY2  21 qY3  22 qY4  23 qY5
// and at constant depth R0 = R1 = R2 = 0, R5 = A ([orientation-separable]).
constexpr int kCarriedByWv = 14;
constexpr int kRowFloats = 16;
// Copies of the row table, chosen by lane: neighbouring pixels, which in
// smooth images share a bin, add to different copies, so an add does not
// wait for the one before it to be stored.
constexpr int kRowCopies = 2;

// Row-table values of pixels u .. u + Lanes(d) of one window group.
template <class D>
HWY_INLINE void SeparableRows(D d, const float* m_row, const float* meyy_row, const float* mexy_row,
                              const float* f_row, const float* wu, const float* dwu_px, float u_minus_u0,
                              const RowInput& r, float* rows) {
  using V = hn::Vec<D>;
  const V m = hn::LoadU(d, m_row), meyy = hn::LoadU(d, meyy_row), mexy = hn::LoadU(d, mexy_row);
  const V f = hn::LoadU(d, f_row);
  const V wuv = hn::LoadU(d, wu), dwuv = hn::LoadU(d, dwu_px);
  const V x = hn::Mul(hn::Iota(d, u_minus_u0), hn::Set(d, r.inv_px));
  const V y = hn::Set(d, r.y), iz = hn::Set(d, r.iz), two = hn::Set(d, 2.0f);
  const V mexx = hn::Sub(m, meyy);
  const V wm = hn::Mul(wuv, m), dm = hn::Mul(dwuv, m), wxm = hn::Mul(wm, x);
  const V pX0 = hn::Neg(hn::Mul(iz, dm));
  const V pX2 = hn::Mul(iz, hn::MulAdd(dm, x, wm));
  // wu (y (2 m - m ey^2) - x m ex ey) + y x dwu m
  const V pX3 = hn::MulAdd(hn::Mul(y, dm), x, hn::Mul(wuv, hn::MulSub(y, hn::MulSub(two, m, meyy), hn::Mul(x, mexy))));
  // wu (x (m ex^2 - 2 m) + y m ex ey) - dwu m (1 + x^2)
  const V pX4 = hn::NegMulAdd(dm, hn::MulAdd(x, x, hn::Set(d, 1.0f)),
                              hn::Mul(wuv, hn::MulAdd(x, hn::NegMulAdd(two, m, mexx), hn::Mul(y, mexy))));
  const V pX5 = hn::Mul(y, dm);
  const V pR3 = hn::Mul(wuv, hn::MulAdd(x, mexx, hn::Mul(y, mexy)));
  const V pR4 = hn::Mul(wuv, hn::MulAdd(x, mexy, hn::Mul(y, meyy)));
  const V q0[8] = {wm, hn::Mul(f, wm), pX0, pX2, pX3, pX4, pX5, hn::Mul(f, pX0)};
  const V q1[8] = {hn::Mul(f, pX2), hn::Mul(f, pX3), hn::Mul(f, pX4), hn::Mul(f, pX5), pR3, pR4, wxm, hn::Mul(f, wxm)};
  StoreRows8<kRowFloats>(d, q0, rows);
  StoreRows8<kRowFloats>(d, q1, rows + 8);
}

// A window table's kPadded floats per bin into the table's 20 columns.
inline void FlushSeparable(int bins, float* ftable, double* t) {
  for (int b = 0; b < bins; ++b) {
    const float* w = ftable + b * kPadded;
    double* row = t + b * kOrientationColumns;
    auto sum = [](float p, float q) { return static_cast<double>(p) + static_cast<double>(q); };
    row[0] += w[0];
    row[1] += w[1];
    row[2] += w[2];
    row[3] += w[14];
    row[4] += sum(w[3], w[15]);
    row[5] += sum(w[4], w[16]);
    row[6] += sum(w[5], w[17]);
    row[7] += sum(w[6], w[18]);
    row[8] += w[7];
    row[9] += w[19];
    row[10] += sum(w[8], w[20]);
    row[11] += sum(w[9], w[21]);
    row[12] += sum(w[10], w[22]);
    row[13] += sum(w[11], w[23]);
    row[17] += w[12];
    row[18] += w[13];
    row[19] += w[0];
  }
  std::fill(ftable, ftable + bins * kPadded, 0.0f);
}

// Calls at(tag, u) on blocks of pixels covering [u_first, u_last): whole
// vectors, the last one shifted back to end at u_last (so it rewrites what
// the one before it wrote; `at` must store only), or single lanes when the
// range is narrower than a vector.
template <class At>
HWY_INLINE void EachRowBlock(int u_first, int u_last, At&& at) {
  const RowTag d;
  const hn::CappedTag<float, 1> d1;
  constexpr int kLanes = static_cast<int>(hn::MaxLanes(RowTag()));
  if (u_last - u_first >= kLanes) {
    for (int u = u_first; u < u_last; u += kLanes) at(d, std::min(u, u_last - kLanes));
  } else {
    for (int u = u_first; u < u_last; ++u) at(d1, u);
  }
}

// The normalised gradient of pixels [u_first, u_last) of the row into gx and
// gy (indexed by u): the only part of the separable pass that depends on the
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

void SeparablePass(const OrientationPassInput& in, double* table, float* scratch) {
  const RowTag d;
  const hn::RebindToSigned<RowTag> di;
  constexpr int kLanes = static_cast<int>(hn::MaxLanes(RowTag()));
  const Intrinsics& cam = in.camera;
  const int n = in.window_count, bins = in.bins;
  const SeparableScratch s = carveSeparable(in, scratch);
  RowInput r = rowInputFor(in, in.gradient);
  void (*row_gradients)(const RowInput&, int, int, float*, float*) =
      in.gradient == GradientFilter::central ? RowGradients<GradientFilter::central>
      : in.gradient == GradientFilter::sobel ? RowGradients<GradientFilter::sobel>
                                             : RowGradients<GradientFilter::visp7>;

  // Groups of windows with the same columns, led by their first window; the
  // leader's u factors in float, zero up to a whole number of vectors.
  int leader[kMaxSeparableWindows], leaders[kMaxSeparableWindows], group_count = 0;
  int v_first = in.image.height, v_last = 0, u_first = in.image.width, u_last = 0;
  int visits[kMaxSeparableWindows];
  for (int k = 0; k < n; ++k) {
    const Window& w = in.windows[k];
    visits[k] = 0;
    leader[k] = k;
    for (int g = 0; g < group_count; ++g)
      if (sameColumns(in.windows[leaders[g]], w)) {
        leader[k] = leaders[g];
        break;
      }
    if (w.u_end <= w.u_begin || w.v_end <= w.v_begin) continue;
    v_first = std::min(v_first, w.v_begin);
    v_last = std::max(v_last, w.v_end);
    u_first = std::min(u_first, w.u_begin);
    u_last = std::max(u_last, w.u_end);
    if (leader[k] != k) continue;
    leaders[group_count++] = k;
    float* wu = s.wu + s.offset[k];
    float* dwu = s.dwu + s.offset[k];
    const int width = w.u_end - w.u_begin;
    std::fill(wu, wu + paddedWidth(w), 0.0f);
    std::fill(dwu, dwu + paddedWidth(w), 0.0f);
    for (int i = 0; i < width; ++i) {
      wu[i] = static_cast<float>(w.wu[i]);
      dwu[i] = static_cast<float>(w.dwu[i] * cam.px);
    }
  }
  std::fill(s.tables, s.tables + static_cast<std::size_t>(n) * bins * kPadded, 0.0f);
  for (float* a : {s.gx, s.gy, s.m, s.meyy, s.mexy, s.f, s.base}) std::fill(a, a + in.image.width + kMaxLanes, 0.0f);

  HWY_ALIGN float rows[kRowFloats * kMaxLanes];
  HWY_ALIGN float row_tables[kRowCopies * kMaxBins * kRowFloats];
  constexpr std::size_t kCopyFloats = kMaxBins * kRowFloats;
  const std::size_t used = static_cast<std::size_t>(bins) * kRowFloats;
  float* row_table = row_tables;
  // Lane weights of the row table: wv, then zero where the window table
  // holds the q part.
  HWY_ALIGN float weights[kRowFloats] = {};
  std::int32_t base[kMaxLanes];
  auto orientations = [&](auto tag, int u) {
    const Orientation<decltype(tag)> o = OrientationOf(tag, hn::LoadU(tag, s.gx + u), hn::LoadU(tag, s.gy + u), r.a, r.bins);
    hn::StoreU(o.m, tag, s.m + u);
    hn::StoreU(hn::Mul(o.m, hn::Mul(o.ey, o.ey)), tag, s.meyy + u);
    hn::StoreU(hn::Mul(o.m, hn::Mul(o.ex, o.ey)), tag, s.mexy + u);
    hn::StoreU(o.f, tag, s.f + u);
    hn::StoreU(o.base, tag, s.base + u);
  };
  for (int v = v_first; v < v_last; ++v) {
    r.row = in.image.data + static_cast<std::ptrdiff_t>(v) * in.image.stride;
    r.y = static_cast<float>((v - cam.v0) / cam.py);
    // This row's orientations, once.
    row_gradients(r, u_first, u_last, s.gx, s.gy);
    EachRowBlock(u_first, u_last, orientations);
    for (int g = 0; g < group_count; ++g) {
      const int lead = leaders[g];
      bool any = false;
      for (int k = lead; k < n && !any; ++k)
        any = leader[k] == lead && v >= in.windows[k].v_begin && v < in.windows[k].v_end;
      if (!any) continue;
      const Window& w = in.windows[lead];
      const float* wu = s.wu + s.offset[lead];
      const float* dwu = s.dwu + s.offset[lead];
      for (int c = 0; c < kRowCopies; ++c) std::fill(row_tables + c * kCopyFloats, row_tables + c * kCopyFloats + used, 0.0f);
      const int width = w.u_end - w.u_begin;
      // Lanes past u_end have zero u factors and add nothing.
      for (int i = 0; i < width; i += kLanes) {
        const int u = w.u_begin + i;
        SeparableRows(d, s.m + u, s.meyy + u, s.mexy + u, s.f + u, wu + i, dwu + i, static_cast<float>(u) - r.u0, r,
                      rows);
        hn::StoreU(hn::ConvertTo(di, hn::LoadU(d, s.base + u)), di, base);
        AddRows<kRowCopies, kRowFloats>(row_tables, rows, base, kLanes);
      }
      for (int c = 1; c < kRowCopies; ++c)
        for (std::size_t i = 0; i < used; i += kLanes)
          hn::StoreU(hn::Add(hn::LoadU(d, row_table + i), hn::LoadU(d, row_tables + c * kCopyFloats + i)), d,
                     row_table + i);
      for (int k = lead; k < n; ++k) {
        const Window& win = in.windows[k];
        if (leader[k] != lead || v < win.v_begin || v >= win.v_end) continue;
        const float wv = static_cast<float>(win.wv[v - win.v_begin]);
        const float dwv = static_cast<float>(win.dwv[v - win.v_begin] * cam.py);
        std::fill(weights, weights + kCarriedByWv, wv);
        // py dwv times the row's constants of q ([orientation-separable]).
        const float q1 = -dwv * r.iz, q2 = dwv * r.iz * r.y, q3 = dwv * (1 + r.y * r.y), q4 = -dwv * r.y, q5 = -dwv;
        float* ftable = s.tables + static_cast<std::size_t>(k) * bins * kPadded;
        for (int b = 0; b < bins; ++b) {
          float* acc = ftable + b * kPadded;
          const float* row = row_table + b * kRowFloats;
          for (int c = 0; c < kRowFloats; c += kLanes)
            hn::StoreU(hn::MulAdd(hn::LoadU(d, weights + c), hn::LoadU(d, row + c), hn::LoadU(d, acc + c)), d, acc + c);
          const float a = row[0], fa = row[1], xm = row[14], fxm = row[15];
          acc[14] += q1 * a;
          acc[15] += q2 * a;
          acc[16] += q3 * a;
          acc[17] += q4 * xm;
          acc[18] += q5 * xm;
          acc[19] += q1 * fa;
          acc[20] += q2 * fa;
          acc[21] += q3 * fa;
          acc[22] += q4 * fxm;
          acc[23] += q5 * fxm;
        }
        visits[k] += width;
        if (visits[k] >= kFlushPixels) {
          FlushSeparable(bins, ftable, table + static_cast<std::size_t>(k) * bins * kOrientationColumns);
          visits[k] = 0;
        }
      }
    }
  }
  for (int k = 0; k < n; ++k)
    FlushSeparable(bins, s.tables + static_cast<std::size_t>(k) * bins * kPadded,
                   table + static_cast<std::size_t>(k) * bins * kOrientationColumns);
}

void OrientationPassTarget(const OrientationPassInput& in, double* table, float* scratch) {
  std::fill(table, table + orientationTableSize(in), 0.0);
  const bool depth_map = in.depth.data != nullptr;
  const bool separable = !depth_map && in.form == JacobianForm::kernel && in.window_count <= kMaxSeparableWindows;
  auto run = [&](auto filter, auto form) {
    constexpr GradientFilter kFilter = decltype(filter)::value;
    constexpr JacobianForm kForm = decltype(form)::value;
    if (separable)
      SeparablePass(in, table, scratch);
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
  return std::max(orientation_simd::windowScratchFloats(in), orientation_simd::separableScratchFloats(in));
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
