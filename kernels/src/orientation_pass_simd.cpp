// Vectorised gradient-orientation histogram pass, compiled once per Highway
// target by foreach_target.h. Per window and window row, vectors of
// Lanes(RowTag) pixels compute the gradient, its magnitude and angle, the
// flow-Jacobian terms and the window's kernel weights
// (docs/derivation.md [orientation-kernel-form], [orientation-spline-form]);
// three transposes make the 20 quantities a pixel adds (padded to 24) into
// three 8-float rows per pixel, and a scalar loop adds each pixel's rows to
// its base bin's row of a float table, flushed into the double table every
// few rows so that float sums stay short.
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
}  // namespace histvs::kernels::orientation_simd
#endif  // HISTVS_KERNELS_ORIENTATION_PASS_SIMD_SHARED_

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "orientation_pass_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

#include "simd_common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace histvs::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using namespace histvs::kernels::orientation_simd;

// atan2(y, x) in (-pi, pi] from Atan on [0, 1]: the octant of (x, y)
// folded onto the first, then unfolded.
template <class D, class V = hn::Vec<D>>
HWY_INLINE V Atan2(D d, V y, V x) {
  const V ax = hn::Abs(x), ay = hn::Abs(y);
  const V hi = hn::Max(ax, ay), lo = hn::Min(ax, ay);
  const auto nonzero = hn::Gt(hi, hn::Zero(d));
  V t = hn::Atan(d, hn::IfThenElseZero(nonzero, hn::Div(lo, hn::IfThenElse(nonzero, hi, hn::Set(d, 1.0f)))));
  t = hn::IfThenElse(hn::Gt(ay, ax), hn::Sub(hn::Set(d, static_cast<float>(M_PI / 2)), t), t);
  t = hn::IfThenElse(hn::Lt(x, hn::Zero(d)), hn::Sub(hn::Set(d, static_cast<float>(M_PI)), t), t);
  return hn::IfThenElse(hn::Lt(y, hn::Zero(d)), hn::Neg(t), t);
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

// The 20 quantities of pixels u .. u + Lanes(d) (the table's columns, plus
// four zero pads), and their base bins; lanes before `skip` or where the
// gradient vanishes add nothing.
template <GradientFilter kFilter, bool kDepthMap, JacobianForm kForm, class D>
HWY_INLINE void PixelRows(D d, const RowInput& r, const float* wu, const float* dwu_px, int u, int skip, float* rows,
                          std::int32_t* base) {
  using V = hn::Vec<D>;
  const hn::RebindToSigned<D> di;
  const V zero = hn::Zero(d), one = hn::Set(d, 1.0f);
  auto gradient = [&](int du_off, int dv_off, V& gx, V& gy) {
    V du, dv;
    GradientSums<kFilter>(d, r.row + static_cast<std::ptrdiff_t>(dv_off) * r.stride + u + du_off, r.stride, du, dv);
    gx = hn::Mul(du, hn::Set(d, r.kx));
    gy = hn::Mul(dv, hn::Set(d, r.ky));
  };
  V gx, gy;
  gradient(0, 0, gx, gy);
  const V m = hn::Sqrt(hn::MulAdd(gx, gx, hn::Mul(gy, gy)));
  auto keep = hn::Gt(m, zero);
  if (skip > 0) keep = hn::AndNot(hn::FirstN(d, static_cast<std::size_t>(skip)), keep);
  const V inv_m = hn::IfThenElseZero(keep, hn::Div(one, hn::IfThenElse(keep, m, one)));
  const V ex = hn::Mul(gx, inv_m), ey = hn::Mul(gy, inv_m);

  // docs/derivation.md [orientation-histogram]: the angle's base bin and fraction.
  const V bins = hn::Set(d, static_cast<float>(r.bins));
  V tbar = hn::Mul(Atan2(d, gy, gx), hn::Set(d, r.a));
  const V edge = hn::Round(tbar);
  tbar = hn::IfThenElse(hn::Lt(hn::Abs(hn::Sub(tbar, edge)), hn::Set(d, static_cast<float>(kOrientationSnap))), edge,
                        tbar);
  tbar = hn::IfThenElse(hn::Lt(tbar, zero), hn::Add(tbar, bins), tbar);
  V fl = hn::Floor(tbar);
  const auto wrap = hn::Ge(fl, bins);
  fl = hn::IfThenElseZero(hn::Not(wrap), fl);
  tbar = hn::IfThenElseZero(hn::Not(wrap), tbar);
  const V f = hn::Sub(tbar, fl);
  hn::StoreU(hn::ConvertTo(di, fl), di, base);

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
  StoreRows8(d, q0, rows);
  StoreRows8(d, q1, rows + 8 * kMaxLanes);
  StoreRows8(d, q2, rows + 16 * kMaxLanes);
}

template <GradientFilter kFilter, bool kDepthMap, JacobianForm kForm>
void Pass(const OrientationPassInput& in, double* table, float* scratch) {
  const RowTag d;
  const hn::CappedTag<float, 1> d1;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const Intrinsics& cam = in.camera;
  HWY_ALIGN float rows[3 * 8 * kMaxLanes];
  HWY_ALIGN float ftable[kMaxBins * kPadded];
  std::int32_t base[kMaxLanes];
  // The current window's u factors in float, indexed by u (one vector of slack).
  float* wu = scratch;
  float* dwu_px = scratch + in.image.width + kMaxLanes;
  RowInput r;
  r.stride = in.image.stride;
  r.depth_stride = in.depth.stride;
  r.iz = static_cast<float>(1.0 / in.depth.constant_z);
  r.kx = static_cast<float>(cam.px) * gradientScale(kFilter);
  r.ky = static_cast<float>(cam.py) * gradientScale(kFilter);
  r.u0 = static_cast<float>(cam.u0);
  r.inv_px = static_cast<float>(1.0 / cam.px);
  r.px = static_cast<float>(cam.px);
  r.py = static_cast<float>(cam.py);
  r.a = static_cast<float>(in.bins / (2 * M_PI));
  r.bins = in.bins;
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
    auto add = [&](int n) {
      for (int j = 0; j < n; ++j) {
        float* row = ftable + base[j] * kPadded;
        for (int c = 0; c < 8; ++c) {
          row[c] += rows[j * 8 + c];
          row[8 + c] += rows[8 * kMaxLanes + j * 8 + c];
          row[16 + c] += rows[16 * kMaxLanes + j * 8 + c];
        }
      }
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
          add(lanes);
        }
      } else {
        for (int u = win.u_begin; u < win.u_end; ++u) {
          PixelRows<kFilter, kDepthMap, kForm>(d1, r, wu, dwu_px, u, 0, rows, base);
          add(1);
        }
      }
      visits += width;
      if (visits >= kFlushPixels) flush();
    }
    flush();
  }
}

void OrientationPassTarget(const OrientationPassInput& in, double* table, float* scratch) {
  std::fill(table, table + orientationTableSize(in), 0.0);
  const bool depth_map = in.depth.data != nullptr;
  auto run = [&](auto filter, auto form) {
    constexpr GradientFilter kFilter = decltype(filter)::value;
    constexpr JacobianForm kForm = decltype(form)::value;
    if (depth_map)
      Pass<kFilter, true, kForm>(in, table, scratch);
    else
      Pass<kFilter, false, kForm>(in, table, scratch);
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
  return 2 * (static_cast<std::size_t>(std::max(in.image.width, 0)) + orientation_simd::kMaxLanes);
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
