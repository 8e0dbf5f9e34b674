// Vectorised joint-histogram and curvature passes (docs/derivation.md section
// 12), compiled once per Highway target by foreach_target.h. Two things make
// them faster than the references: 8-bit intensities take 256 values, so
// every pixel's spline footprint (its base bin and the four phi, phi',
// phi'') comes from a table built once per call; and each pixel's
// contribution lands on four runs of consecutive bins, so a pixel adds
// four 24-double rows to D (four bins of the desired image times six
// derivatives) and four 4-double rows to P, in vectors of up to four
// doubles, with no scatter conflict. Sums stay in double.
#include "histvs_kernels/joint_histogram.hpp"

#include <algorithm>
#include <cmath>

#include "histvs_kernels/gradient.hpp"
#include "joint_histogram_pixel.hpp"

#ifndef HISTVS_KERNELS_JOINT_HISTOGRAM_SIMD_SHARED_
#define HISTVS_KERNELS_JOINT_HISTOGRAM_SIMD_SHARED_
namespace histvs::kernels::joint_simd {

// One intensity level's footprint (docs/derivation.md [mi-bins]).
struct Level {
  int row = 0;
  double phi[4] = {}, d1[4] = {}, d2[4] = {};
};

inline void levels(int bins, int order, Level* out) {
  const double s = (bins - 1) / 255.0;
  for (int i = 0; i < 256; ++i) {
    const joint_detail::Footprint fp = joint_detail::footprint(i * s, bins, order);
    out[i].row = fp.row;
    for (int q = 0; q < 4; ++q) {
      out[i].phi[q] = fp.s[q].phi;
      out[i].d1[q] = fp.s[q].d1;
      out[i].d2[q] = fp.s[q].d2;
    }
  }
}

using joint_detail::depthAt;
using joint_detail::luminanceRow;

}  // namespace histvs::kernels::joint_simd
#endif  // HISTVS_KERNELS_JOINT_HISTOGRAM_SIMD_SHARED_

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "joint_histogram_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace histvs::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using namespace histvs::kernels::joint_simd;

// Up to four doubles: every run below (4, 8, 24 doubles) is a multiple.
using Run4 = hn::CappedTag<double, 4>;

// dst[0 .. n) += a * src[0 .. n), n a multiple of 4.
HWY_INLINE void AddScaled(double* HWY_RESTRICT dst, const double* HWY_RESTRICT src, double a, int n) {
  const Run4 d;
  const auto va = hn::Set(d, a);
  const int lanes = static_cast<int>(hn::Lanes(d));
  for (int i = 0; i < n; i += lanes) hn::StoreU(hn::MulAdd(va, hn::LoadU(d, src + i), hn::LoadU(d, dst + i)), d, dst + i);
}

void JointHistogramPassTarget(const JointHistogramInput& in, double* table) {
  std::fill(table, table + jointTableSize(in), 0.0);
  HWY_ALIGN Level lv[256];
  levels(in.bins, in.order, lv);
  const int nb = miBinCount(in.bins);
  const std::size_t bb = static_cast<std::size_t>(nb) * nb;
  const double s = (in.bins - 1) / 255.0;
  const Intrinsics& cam = in.camera;
  const std::uint8_t* gimg = in.gradient_image ? in.gradient_image : in.current.data;
  const std::ptrdiff_t gstride = in.gradient_image ? in.gradient_stride : in.current.stride;
  HWY_ALIGN double rowP[4], rowD[24];
  for (int k = 0; k < in.window_count; ++k) {
    const Window& win = in.windows[k];
    double* P = table + jointTableStride(in.bins) * k;
    double* D = P + bb;
    for (int v = win.v_begin; v < win.v_end; ++v) {
      const double wv = win.wv[v - win.v_begin], dwv = win.dwv[v - win.v_begin];
      const double y = (v - cam.v0) / cam.py;
      const std::uint8_t* cur = in.current.data + static_cast<std::ptrdiff_t>(v) * in.current.stride;
      const std::uint8_t* des = in.desired.data + static_cast<std::ptrdiff_t>(v) * in.desired.stride;
      for (int u = win.u_begin; u < win.u_end; ++u) {
        const double wu = win.wu[u - win.u_begin], w = wu * wv;
        const Level& c = lv[cur[u]];
        const Level& t = lv[des[u]];
        for (int b = 0; b < 4; ++b) rowP[b] = w * t.phi[b];
        for (int a = 0; a < 4; ++a) AddScaled(P + (c.row + a) * nb + t.row, rowP, c.phi[a], 4);
        if (!in.derivatives) continue;
        const double x = (u - cam.u0) / cam.px, iz = 1.0 / depthAt(in.depth, u, v);
        double* Drow = D + (static_cast<std::size_t>(c.row) * nb + t.row) * 6;
        if (in.form == JacobianForm::spline) {
          const PixelGradient g = gradientAt(gimg, gstride, u, v, in.gradient);
          double li[6];
          luminanceRow(g.du * cam.px, g.dv * cam.py, x, y, iz, li);
          for (int b = 0; b < 4; ++b)
            for (int j = 0; j < 6; ++j) rowD[6 * b + j] = t.phi[b] * li[j];
          for (int a = 0; a < 4; ++a) AddScaled(Drow + a * nb * 6, rowD, w * c.d1[a] * s, 24);
          continue;
        }
        // docs/derivation.md [mi-kernel-weight], as in the reference.
        const PixelGradient gd = gradientAt(in.desired.data, in.desired.stride, u, v, in.gradient);
        const double dx = gd.du * cam.px * s, dy = gd.dv * cam.py * s;
        const double gx = win.dwu[u - win.u_begin] * wv * cam.px, gy = wu * dwv * cam.py;
        double izx = 0, izy = 0;
        if (in.depth.data) {
          izx = 0.5 * (1.0 / depthAt(in.depth, u + 1, v) - 1.0 / depthAt(in.depth, u - 1, v)) * cam.px;
          izy = 0.5 * (1.0 / depthAt(in.depth, u, v + 1) - 1.0 / depthAt(in.depth, u, v - 1)) * cam.py;
        }
        const double div[6] = {-izx, -izy, 2 * iz + x * izx + y * izy, 3 * y, -3 * x, 0};
        for (int b = 0; b < 4; ++b) {
          const double psi = t.phi[b], dpsi = t.d1[b];
          const double Gx = psi * gx + w * dpsi * dx, Gy = psi * gy + w * dpsi * dy, wd = w * psi;
          joint_detail::kernelWeight(Gx, Gy, wd, x, y, iz, div, rowD + 6 * b);
        }
        for (int a = 0; a < 4; ++a) AddScaled(Drow + a * nb * 6, rowD, c.phi[a], 24);
      }
    }
  }
}

void JointCurvaturePassTarget(const JointHistogramInput& in, const double* weights, double* out) {
  std::fill(out, out + static_cast<std::size_t>(in.window_count) * kCurvatureColumns, 0.0);
  HWY_ALIGN Level lv[256];
  levels(in.bins, in.order, lv);
  const int nb = miBinCount(in.bins);
  const double s = (in.bins - 1) / 255.0;
  const Intrinsics& cam = in.camera;
  const std::uint8_t* gimg = in.gradient_image ? in.gradient_image : in.current.data;
  const std::ptrdiff_t gstride = in.gradient_image ? in.gradient_stride : in.current.stride;
  const Run4 d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  HWY_ALIGN double sum[48], li[8] = {};
  for (int k = 0; k < in.window_count; ++k) {
    const Window& win = in.windows[k];
    const double* tk = weights + static_cast<std::size_t>(nb) * nb * k;
    std::fill(sum, sum + 48, 0.0);
    for (int v = win.v_begin; v < win.v_end; ++v) {
      const double wv = win.wv[v - win.v_begin];
      const double y = (v - cam.v0) / cam.py;
      const std::uint8_t* cur = in.current.data + static_cast<std::ptrdiff_t>(v) * in.current.stride;
      const std::uint8_t* des = in.desired.data + static_cast<std::ptrdiff_t>(v) * in.desired.stride;
      for (int u = win.u_begin; u < win.u_end; ++u) {
        const Level& c = lv[cur[u]];
        const Level& t = lv[des[u]];
        // sum_ab phi''_a psi_b t_ab: one 4-wide product per current bin.
        auto acc = hn::Zero(d);
        for (int b = 0; b < 4; b += lanes) {
          const auto psi = hn::LoadU(d, t.phi + b);
          for (int a = 0; a < 4; ++a)
            acc = hn::MulAdd(hn::Mul(hn::Set(d, c.d2[a]), psi), hn::LoadU(d, tk + (c.row + a) * nb + t.row + b), acc);
        }
        const double weight = hn::GetLane(hn::SumOfLanes(d, acc)) * win.wu[u - win.u_begin] * wv * s * s;
        if (weight == 0) continue;
        const double x = (u - cam.u0) / cam.px, iz = 1.0 / depthAt(in.depth, u, v);
        const PixelGradient g = gradientAt(gimg, gstride, u, v, in.gradient);
        luminanceRow(g.du * cam.px, g.dv * cam.py, x, y, iz, li);
        // Row r of the full 6 x 6 outer product, padded to 8 doubles by
        // li[6] = li[7] = 0.
        for (int r = 0; r < 6; ++r) AddScaled(sum + 8 * r, li, weight * li[r], 8);
      }
    }
    double* o = out + static_cast<std::size_t>(k) * kCurvatureColumns;
    int n = 0;
    for (int r = 0; r < 6; ++r)
      for (int q = r; q < 6; ++q) o[n++] = sum[8 * r + q];
  }
}

}  // namespace histvs::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace histvs::kernels {

HWY_EXPORT(JointHistogramPassTarget);
HWY_EXPORT(JointCurvaturePassTarget);

// Non-integer images have no level table: they take the reference.
void jointHistogramPass(const JointHistogramInput& in, double* table) {
  if (in.float_current) return jointHistogramPassScalar(in, table);
  HWY_DYNAMIC_DISPATCH(JointHistogramPassTarget)(in, table);
}

void jointCurvaturePass(const JointHistogramInput& in, const double* weights, double* out) {
  if (in.float_current) return jointCurvaturePassScalar(in, weights, out);
  HWY_DYNAMIC_DISPATCH(JointCurvaturePassTarget)(in, weights, out);
}

}  // namespace histvs::kernels
#endif  // HWY_ONCE
