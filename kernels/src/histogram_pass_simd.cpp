// Vectorised histogram pass (MATH.md s.3, s.6, s.7), compiled once per
// Highway target by foreach_target.h, plus the target control of simd.hpp.
//
// Per window and window row, vectors of Lanes(RowTag) pixels compute the 8
// quantities a pixel adds (w, six Jacobian moments, a visit count); a
// transpose makes them one 8-float row per pixel, and a scalar loop adds each
// row to the row of its 8-bit level in a float level table. The kernel form
// with constant Z skips the vectors and the transpose: its row is separable
// (KernelWindow), two products of per-column and per-row factors. Indexing
// by level rather than by bin keeps bin, fraction and their double rounding
// out of the scatter: the float tables are flushed into a double level
// table, and each level's (i0, f) is applied once per window, in double,
// when the window is finished. Each window starts from cleared tables, so its
// result does not depend on the other windows of the call.
#include "histvs_kernels/simd.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

#ifndef HISTVS_KERNELS_HISTOGRAM_PASS_SIMD_SHARED_
#define HISTVS_KERNELS_HISTOGRAM_PASS_SIMD_SHARED_
namespace histvs::kernels::histogram_simd {

constexpr int kLevels = 256;
constexpr int kRowFloats = 8;  // w, 6 moments, visit count
// Interleaved copies of the level table, chosen by column: neighbouring
// pixels, which in smooth images share a level, add to different copies, so
// a row add need not wait for the previous pixel's store (MATH.md s.6). Two
// measured as fast as four, and keep the tables (16 KB) inside L1.
constexpr int kCopies = 2;
constexpr std::size_t kCopyFloats = static_cast<std::size_t>(kLevels) * kRowFloats;
// Pixel visits between flushes of the float tables into double: one float
// accumulator then takes at most ~kFlushVisits / kCopies additions, which
// keeps its rounding near 1e-6 relative.
constexpr int kFlushVisits = 4096;
constexpr int kMaxLanes = 8;  // Lanes(RowTag) on every target
constexpr std::size_t kAlignFloats = 16;

// Floats per column of the kernel form's u-factors F1, F2 (see KernelWindow).
constexpr int kFactorFloats = 2 * kRowFloats;

struct Scratch {
  float* tables;   // kCopies x kLevels x kRowFloats
  float* wu;       // current window's wu in float, from u_begin
  float* gu;       // current window's dwu * px in float, from u_begin
  float* rows;     // kMaxLanes transposed pixel rows
  float* factors;  // current window's F1(u), F2(u) (kFactorFloats per column)
};

inline std::size_t scratchFloats(int width) {
  const std::size_t per_column = static_cast<std::size_t>(std::max(width, 0)) + kMaxLanes;
  return kAlignFloats + kCopies * kCopyFloats + kMaxLanes * kRowFloats + (2 + kFactorFloats) * per_column;
}

inline Scratch carve(float* scratch, int width) {
  constexpr std::uintptr_t bytes = kAlignFloats * sizeof(float);
  const auto addr = reinterpret_cast<std::uintptr_t>(scratch);
  float* p = scratch + (((addr + bytes - 1) & ~(bytes - 1)) - addr) / sizeof(float);
  const std::size_t per_column = static_cast<std::size_t>(std::max(width, 0)) + kMaxLanes;
  Scratch s;
  s.tables = p;
  s.rows = s.tables + kCopies * kCopyFloats;
  s.factors = s.rows + kMaxLanes * kRowFloats;  // aligned, like tables and rows
  s.wu = s.factors + kFactorFloats * per_column;
  s.gu = s.wu + per_column;
  return s;
}

// Base bin and fraction of every 8-bit level, computed exactly as
// histogramPassScalar does (MATH.md s.3, floor convention), so that levels on
// a knot land in the same bin as in the reference; and the current window's
// level table in double, into which each flush adds the float tables. Levels
// are mapped to bins once per window, when the window is finished.
struct Levels {
  int i0[kLevels];
  double f[kLevels];
  alignas(64) double sums[kLevels * kRowFloats];
};

inline void levelBins(int bins, Levels* lb) {
  const double scale = (bins - 1) / 255.0;
  for (int l = 0; l < kLevels; ++l) {
    const double ibar = l * scale;
    lb->i0[l] = std::clamp(static_cast<int>(std::floor(ibar)), 0, bins - 2);
    lb->f[l] = ibar - lb->i0[l];
  }
}

// What ComputeRows needs for one window row; float copies of the doubles.
struct RowParams {
  const std::uint8_t* image = nullptr;  // pixel (0, v)
  std::ptrdiff_t stride = 0;
  const float* depth = nullptr;  // depth at (0, v), null for constant Z
  std::ptrdiff_t depth_stride = 0;
  const float* wu = nullptr;  // Scratch::wu
  const float* gu = nullptr;  // Scratch::gu
  int u_begin = 0;
  float wv = 0, gv = 0;    // wv and dwv * py of this row
  float y = 0, iz = 0;     // normalised y; 1 / constant_z
  float kx = 0, ky = 0;    // px, py times the filter's normalisation
  float half_px = 0, half_py = 0;
  float u0 = 0, inv_px = 0;
};

}  // namespace histvs::kernels::histogram_simd
#endif  // HISTVS_KERNELS_HISTOGRAM_PASS_SIMD_SHARED_

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "histogram_pass_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "simd_common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace histvs::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using namespace histvs::kernels::histogram_simd;

static_assert(hn::MaxLanes(RowTag()) <= kMaxLanes);

// The 8 quantities of pixels u .. u + Lanes(d) of the row, transposed into
// `rows` (8 floats per pixel): w, then w L_I (spline, MATH.md s.2-3) or c(x)
// (kernel, MATH.md s.7), then a visit count of 1.
template <JacobianForm kForm, GradientFilter kFilter, bool kDepthMap, class D>
HWY_INLINE void ComputeRows(D d, const RowParams& r, int u, float* HWY_RESTRICT rows) {
  using V = hn::Vec<D>;
  const V x = hn::Mul(hn::Iota(d, static_cast<float>(u) - r.u0), hn::Set(d, r.inv_px));
  const V y = hn::Set(d, r.y);
  const V xy = hn::Mul(x, y);
  const V one = hn::Set(d, 1.0f);
  const V wu = hn::LoadU(d, r.wu + (u - r.u_begin));
  const V w = hn::Mul(wu, hn::Set(d, r.wv));
  V iz = hn::Set(d, r.iz);
  if constexpr (kDepthMap) iz = hn::Div(one, hn::LoadU(d, r.depth + u));

  V p[8];
  p[0] = w;
  if constexpr (kForm == JacobianForm::spline) {
    V du, dv;
    GradientSums<kFilter>(d, r.image + u, r.stride, du, dv);
    const V wix = hn::Mul(w, hn::Mul(du, hn::Set(d, r.kx)));
    const V wiy = hn::Mul(w, hn::Mul(dv, hn::Set(d, r.ky)));
    p[1] = hn::Mul(wix, iz);
    p[2] = hn::Mul(wiy, iz);
    p[3] = hn::Neg(hn::Mul(hn::MulAdd(x, wix, hn::Mul(y, wiy)), iz));
    p[4] = hn::NegMulSub(xy, wix, hn::Mul(hn::Set(d, 1.0f + r.y * r.y), wiy));
    p[5] = hn::MulAdd(hn::MulAdd(x, x, one), wix, hn::Mul(xy, wiy));
    p[6] = hn::MulSub(x, wiy, hn::Mul(y, wix));
  } else {
    const V gx = hn::Mul(hn::LoadU(d, r.gu + (u - r.u_begin)), hn::Set(d, r.wv));
    const V gy = hn::Mul(wu, hn::Set(d, r.gv));
    const V div_w = hn::Mul(w, hn::Add(iz, iz));  // w dLx/dx + w dLy/dy, first terms
    const V c4 = hn::MulAdd(gx, xy, hn::MulAdd(gy, hn::Set(d, 1.0f + r.y * r.y), hn::Mul(w, hn::Set(d, 3.0f * r.y))));
    const V c5 = hn::Neg(hn::MulAdd(gx, hn::MulAdd(x, x, one), hn::MulAdd(gy, xy, hn::Mul(w, hn::Mul(hn::Set(d, 3.0f), x)))));
    if constexpr (kDepthMap) {
      // grad(1/Z) by central differences, as 1/zr - 1/zl = (zl - zr) / (zl zr):
      // the depths are subtracted before any rounding, which keeps the
      // small difference accurate in float.
      const float* z = r.depth + u;
      const V zl = hn::LoadU(d, z - 1), zr = hn::LoadU(d, z + 1);
      const V zu = hn::LoadU(d, z - r.depth_stride), zd = hn::LoadU(d, z + r.depth_stride);
      const V izx = hn::Mul(hn::Set(d, r.half_px), hn::Div(hn::Sub(zl, zr), hn::Mul(zl, zr)));
      const V izy = hn::Mul(hn::Set(d, r.half_py), hn::Div(hn::Sub(zu, zd), hn::Mul(zu, zd)));
      p[1] = hn::Neg(hn::MulAdd(gx, iz, hn::Mul(w, izx)));
      p[2] = hn::Neg(hn::MulAdd(gy, iz, hn::Mul(w, izy)));
      p[3] = hn::MulAdd(hn::MulAdd(gx, x, hn::Mul(gy, y)), iz,
                        hn::MulAdd(w, hn::MulAdd(x, izx, hn::Mul(y, izy)), div_w));
    } else {
      p[1] = hn::Neg(hn::Mul(gx, iz));
      p[2] = hn::Neg(hn::Mul(gy, iz));
      p[3] = hn::MulAdd(hn::MulAdd(gx, x, hn::Mul(gy, y)), iz, div_w);
    }
    p[4] = c4;
    p[5] = c5;
    p[6] = hn::MulSub(gx, y, hn::Mul(gy, x));
  }
  p[7] = one;
  StoreRows8(d, p, rows);
}

// Adds pixel rows first .. count - 1 to the rows of their levels; pixel u + j
// goes to copy (u + j) mod kCopies.
HWY_INLINE void Scatter(const std::uint8_t* levels, int u, int first, int count, const float* HWY_RESTRICT rows,
                        float* HWY_RESTRICT tables) {
  const RowTag d;
  constexpr int kL = static_cast<int>(hn::MaxLanes(RowTag()));
  for (int j = first; j < count; ++j) {
    float* t = tables + static_cast<std::size_t>((u + j) & (kCopies - 1)) * kCopyFloats +
               static_cast<std::size_t>(levels[j]) * kRowFloats;
    const float* s = rows + j * kRowFloats;
    for (int o = 0; o < kRowFloats; o += kL) hn::StoreU(hn::Add(hn::LoadU(d, t + o), hn::LoadU(d, s + o)), d, t + o);
  }
}

// Adds the float level tables (all copies) into the double level table
// lb.sums and clears them: branch-free, whole tables, in double.
HWY_NOINLINE void Flush(float* HWY_RESTRICT tables, Levels& lb) {
  const hn::CappedTag<double, kRowFloats> dd;
  const hn::Rebind<float, decltype(dd)> df;
  const std::size_t n = hn::Lanes(dd);
  double* HWY_RESTRICT sums = lb.sums;
  for (std::size_t i = 0; i < kCopyFloats; i += n) {
    auto acc = hn::Load(dd, sums + i);
    for (int c = 0; c < kCopies; ++c) {
      float* p = tables + c * kCopyFloats + i;
      acc = hn::Add(acc, hn::PromoteTo(dd, hn::Load(df, p)));
      hn::Store(hn::Zero(df), df, p);
    }
    hn::Store(acc, dd, sums + i);
  }
}

// Maps the window's double level table onto its bins (columns as in
// histogram_pass.hpp) and clears it. Levels map to bins in increasing runs
// (i0 is non-decreasing in the level), so each bin sums its run's rows and
// their f-weighted rows in vectors, then adds them to its table row once.
template <JacobianForm kForm>
void Finish(Levels& lb, double* HWY_RESTRICT window_table) {
  const hn::CappedTag<double, kRowFloats> dd;
  const std::size_t n = hn::Lanes(dd);
  constexpr int cols = tableColumns(kForm);
  HWY_ALIGN double sum[kRowFloats], fsum[kRowFloats];
  for (int first = 0; first < kLevels;) {
    const int bin = lb.i0[first];
    int end = first + 1;
    while (end < kLevels && lb.i0[end] == bin) ++end;
    for (std::size_t o = 0; o < kRowFloats; o += n) {
      auto acc = hn::Zero(dd), facc = hn::Zero(dd);
      for (int l = first; l < end; ++l) {
        double* p = lb.sums + static_cast<std::size_t>(l) * kRowFloats + o;
        const auto x = hn::Load(dd, p);
        acc = hn::Add(acc, x);
        facc = hn::MulAdd(hn::Set(dd, lb.f[l]), x, facc);
        hn::Store(hn::Zero(dd), dd, p);
      }
      hn::Store(acc, dd, sum + o);
      hn::Store(facc, dd, fsum + o);
    }
    double* b = window_table + static_cast<std::size_t>(bin) * cols;
    b[0] += sum[0];
    b[1] += fsum[0];
    for (int j = 0; j < 6; ++j) {
      b[2 + j] += sum[1 + j];
      if constexpr (kForm == JacobianForm::kernel) b[8 + j] += fsum[1 + j];
    }
    first = end;
  }
}

// The kernel form with constant Z (MATH.md s.7), one window. Its c(x) is a
// sum of products of u-only and v-only factors: with a = wu, b = dwu px and
// x = (u - u0) / px per column, and wv, g = dwv py and y = (v - v0) / py per
// row, a pixel's 8 quantities (w, c_1..c_6, visit count) are, lane-wise,
//   F1(u) W1(v) + F2(u) W2(v)
//   F1 = [a, b, a, b x, b x, b (1 + x^2), b, 1]
//   F2 = [0, 0, 0, a, a, a x, a x, 0]
//   W1 = [wv, -wv/Z, -g/Z, wv/Z, wv y, -wv, wv y, 1]
//   W2 = [0, 0, 0, (g y + 2 wv)/Z, g (1 + y^2) + 3 wv y, -(g y + 3 wv), -g, 0].
// F1, F2 are tabulated once per window (in double, rounded to float), W1, W2
// once per row, so a pixel costs one multiply, one multiply-add and the
// table add, already in row layout: no per-pixel transpose.
template <JacobianForm kForm>
void KernelWindow(const HistogramPassInput& in, const Window& win, const Scratch& s, Levels& lb,
                  double* HWY_RESTRICT window_table) {
  const RowTag d;
  using V = hn::Vec<RowTag>;
  constexpr int kL = static_cast<int>(hn::MaxLanes(RowTag()));
  constexpr int kParts = kRowFloats / kL;
  const Intrinsics& cam = in.camera;
  const int width = win.u_end - win.u_begin;
  const double iz = 1.0 / in.depth.constant_z;
  static_assert(kCopies == 2);
  float* HWY_RESTRICT even = s.tables;
  float* HWY_RESTRICT odd = s.tables + kCopyFloats;
  const float* HWY_RESTRICT factors = s.factors;
  const int u_begin = win.u_begin, u_end = win.u_end;
  for (int i = 0; i < width; ++i) {
    const double a = win.wu[i], b = win.dwu[i] * cam.px, x = (win.u_begin + i - cam.u0) / cam.px;
    const double f[kFactorFloats] = {a, b, a, b * x, b * x, b * (1 + x * x), b, 1,
                                     0, 0, 0, a, a, a * x, a * x, 0};
    float* out = s.factors + static_cast<std::size_t>(i) * kFactorFloats;
    for (int j = 0; j < kFactorFloats; ++j) out[j] = static_cast<float>(f[j]);
  }
  int visits = 0;
  for (int v = win.v_begin; v < win.v_end; ++v) {
    const double wv = win.wv[v - win.v_begin], g = win.dwv[v - win.v_begin] * cam.py, y = (v - cam.v0) / cam.py;
    const double w1[kRowFloats] = {wv, -wv * iz, -g * iz, wv * iz, wv * y, -wv, wv * y, 1};
    const double w2[kRowFloats] = {0, 0, 0, (g * y + 2 * wv) * iz, g * (1 + y * y) + 3 * wv * y, -(g * y + 3 * wv), -g, 0};
    HWY_ALIGN float w12[2 * kRowFloats];
    for (int j = 0; j < kRowFloats; ++j) {
      w12[j] = static_cast<float>(w1[j]);
      w12[kRowFloats + j] = static_cast<float>(w2[j]);
    }
    V W1[kParts], W2[kParts];
    for (int p = 0; p < kParts; ++p) {
      W1[p] = hn::Load(d, w12 + p * kL);
      W2[p] = hn::Load(d, w12 + kRowFloats + p * kL);
    }
    const std::uint8_t* HWY_RESTRICT image = in.image.data + static_cast<std::ptrdiff_t>(v) * in.image.stride;
    auto add = [&](float* HWY_RESTRICT t, const float* HWY_RESTRICT f) HWY_ATTR {
      for (int p = 0; p < kParts; ++p) {
        const V r = hn::MulAdd(hn::Load(d, f + kRowFloats + p * kL), W2[p], hn::Mul(hn::Load(d, f + p * kL), W1[p]));
        hn::Store(hn::Add(hn::Load(d, t + p * kL), r), d, t + p * kL);
      }
    };
    // Column u adds to copy u mod 2 (kCopies == 2), in pairs of columns.
    const float* HWY_RESTRICT f = factors;
    int u = u_begin;
    if (u & 1) {
      add(odd + static_cast<std::size_t>(image[u]) * kRowFloats, f);
      ++u;
      f += kFactorFloats;
    }
    for (; u + 1 < u_end; u += 2, f += 2 * kFactorFloats) {
      add(even + static_cast<std::size_t>(image[u]) * kRowFloats, f);
      add(odd + static_cast<std::size_t>(image[u + 1]) * kRowFloats, f + kFactorFloats);
    }
    if (u < u_end) add(even + static_cast<std::size_t>(image[u]) * kRowFloats, f);
    visits += width;
    if (visits >= kFlushVisits) {
      Flush(s.tables, lb);
      visits = 0;
    }
  }
  if (visits > 0) Flush(s.tables, lb);
  Finish<kForm>(lb, window_table);
}

template <JacobianForm kForm, GradientFilter kFilter, bool kDepthMap>
void WindowsPass(const HistogramPassInput& in, double* table, const Scratch& s, Levels& lb) {
  const RowTag d;
  const hn::CappedTag<float, 1> d1;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const Intrinsics& cam = in.camera;
  const std::size_t window_floats = static_cast<std::size_t>(in.bins) * tableColumns(kForm);

  RowParams r;
  r.stride = in.image.stride;
  r.depth_stride = in.depth.stride;
  r.wu = s.wu;
  r.gu = s.gu;
  r.iz = static_cast<float>(1.0 / in.depth.constant_z);
  r.kx = static_cast<float>(cam.px) * gradientScale(kFilter);
  r.ky = static_cast<float>(cam.py) * gradientScale(kFilter);
  r.half_px = static_cast<float>(0.5 * cam.px);
  r.half_py = static_cast<float>(0.5 * cam.py);
  r.u0 = static_cast<float>(cam.u0);
  r.inv_px = static_cast<float>(1.0 / cam.px);

  for (int k = 0; k < in.window_count; ++k) {
    const Window& win = in.windows[k];
    const int width = win.u_end - win.u_begin;
    if (width <= 0 || win.v_end <= win.v_begin) continue;
    double* window_table = table + static_cast<std::size_t>(k) * window_floats;
    if constexpr (kForm == JacobianForm::kernel && !kDepthMap) {
      KernelWindow<kForm>(in, win, s, lb, window_table);
      continue;
    }
    for (int i = 0; i < width; ++i) {
      s.wu[i] = static_cast<float>(win.wu[i]);
      if constexpr (kForm == JacobianForm::kernel) s.gu[i] = static_cast<float>(win.dwu[i] * cam.px);
    }
    r.u_begin = win.u_begin;
    int visits = 0;
    for (int v = win.v_begin; v < win.v_end; ++v) {
      r.image = in.image.data + static_cast<std::ptrdiff_t>(v) * in.image.stride;
      if constexpr (kDepthMap) r.depth = in.depth.data + static_cast<std::ptrdiff_t>(v) * in.depth.stride;
      r.wv = static_cast<float>(win.wv[v - win.v_begin]);
      if constexpr (kForm == JacobianForm::kernel) r.gv = static_cast<float>(win.dwv[v - win.v_begin] * cam.py);
      r.y = static_cast<float>((v - cam.v0) / cam.py);
      if (width >= lanes) {
        // The last block is shifted back to end at u_end and adds only the
        // pixels the previous blocks did not, so no load leaves the window.
        for (int u = win.u_begin; u < win.u_end; u += lanes) {
          const int start = std::min(u, win.u_end - lanes);
          ComputeRows<kForm, kFilter, kDepthMap>(d, r, start, s.rows);
          Scatter(r.image + start, start, u - start, lanes, s.rows, s.tables);
        }
      } else {
        for (int u = win.u_begin; u < win.u_end; ++u) {
          ComputeRows<kForm, kFilter, kDepthMap>(d1, r, u, s.rows);
          Scatter(r.image + u, u, 0, 1, s.rows, s.tables);
        }
      }
      visits += width;
      if (visits >= kFlushVisits) {
        Flush(s.tables, lb);
        visits = 0;
      }
    }
    if (visits > 0) Flush(s.tables, lb);
    Finish<kForm>(lb, window_table);
  }
}

template <JacobianForm kForm, bool kDepthMap>
void WithFilter(const HistogramPassInput& in, double* table, const Scratch& s, Levels& lb) {
  if constexpr (kForm == JacobianForm::kernel) {
    // The kernel form never reads the image gradient.
    WindowsPass<kForm, GradientFilter::central, kDepthMap>(in, table, s, lb);
  } else {
    switch (in.gradient) {
      case GradientFilter::central:
        return WindowsPass<kForm, GradientFilter::central, kDepthMap>(in, table, s, lb);
      case GradientFilter::sobel:
        return WindowsPass<kForm, GradientFilter::sobel, kDepthMap>(in, table, s, lb);
      case GradientFilter::visp7:
        return WindowsPass<kForm, GradientFilter::visp7, kDepthMap>(in, table, s, lb);
    }
  }
}

void HistogramPassTarget(const HistogramPassInput& in, double* table, float* scratch) {
  std::fill(table, table + tableSize(in), 0.0);
  const Scratch s = carve(scratch, in.image.width);
  std::fill(s.tables, s.tables + kCopies * kCopyFloats, 0.0f);
  Levels lb;
  levelBins(in.bins, &lb);
  std::fill(lb.sums, lb.sums + kLevels * kRowFloats, 0.0);
  const bool depth_map = in.depth.data != nullptr;
  if (in.form == JacobianForm::spline) {
    if (depth_map)
      WithFilter<JacobianForm::spline, true>(in, table, s, lb);
    else
      WithFilter<JacobianForm::spline, false>(in, table, s, lb);
  } else {
    if (depth_map)
      WithFilter<JacobianForm::kernel, true>(in, table, s, lb);
    else
      WithFilter<JacobianForm::kernel, false>(in, table, s, lb);
  }
}

std::int64_t DispatchedTarget() { return HWY_TARGET; }

}  // namespace histvs::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace histvs::kernels {

HWY_EXPORT(HistogramPassTarget);
HWY_EXPORT(DispatchedTarget);

std::size_t histogramScratchFloats(const HistogramPassInput& in) {
  return histogram_simd::scratchFloats(in.image.width);
}

void histogramPass(const HistogramPassInput& in, double* table, float* scratch) {
  if (in.float_image) {
    histogramPassScalar(in, table);
    return;
  }
  HWY_DYNAMIC_DISPATCH(HistogramPassTarget)(in, table, scratch);
}

namespace {

// What the CPU runs, read before any forceTarget mock can hide it.
std::int64_t cpuTargets() {
  static const std::int64_t targets = hwy::SupportedTargets();
  return targets;
}

}  // namespace

std::vector<SimdTarget> compiledTargets() {
  const std::int64_t cpu = cpuTargets();
  std::vector<SimdTarget> out;
  for (std::int64_t rest = HWY_TARGETS; rest != 0; rest &= rest - 1) {
    const std::int64_t id = rest & -rest;
    out.push_back({id, hwy::TargetName(id), (cpu & id) != 0});
  }
  return out;
}

bool forceTarget(std::int64_t id) {
  const bool single = id > 0 && (id & (id - 1)) == 0;
  if (!single || (id & HWY_TARGETS) == 0 || (id & cpuTargets()) == 0) return false;
  hwy::SetSupportedTargetsForTest(id);
  return true;
}

void resetTarget() {
  cpuTargets();
  hwy::SetSupportedTargetsForTest(0);
}

std::string activeTarget() { return hwy::TargetName(HWY_DYNAMIC_DISPATCH(DispatchedTarget)()); }

}  // namespace histvs::kernels
#endif  // HWY_ONCE
