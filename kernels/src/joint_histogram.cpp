#include "histvs_kernels/joint_histogram.hpp"

#include <algorithm>
#include <cmath>

#include "histvs_kernels/gradient.hpp"
#include "joint_histogram_pixel.hpp"

namespace histvs::kernels {

SplineValue bspline(int order, double t) {
  const double a = std::abs(t), sg = t < 0 ? -1.0 : 1.0;
  if (order == 3) {
    // docs/derivation.md [mi-spline-quadratic]
    if (a < 0.5) return {0.75 - a * a, -2 * t, -2};
    if (a < 1.5) return {0.5 * (1.5 - a) * (1.5 - a), -sg * (1.5 - a), 1};
    return {};
  }
  // docs/derivation.md [mi-spline-cubic]
  if (a < 1) return {2.0 / 3.0 - a * a + 0.5 * a * a * a, -2 * t + 1.5 * t * a, -2 + 3 * a};
  if (a < 2) return {(2 - a) * (2 - a) * (2 - a) / 6.0, -sg * 0.5 * (2 - a) * (2 - a), 2 - a};
  return {};
}

namespace {

using joint_detail::depthAt;
using joint_detail::luminanceRow;

using joint_detail::footprint;
using joint_detail::Footprint;

struct Pixel {
  int u, v;
  double x, y, iz, w;
  double gx, gy;  // window gradient in normalised units
};

template <class Visit>
void forEachPixel(const JointHistogramInput& in, Visit&& visit) {
  const Intrinsics& cam = in.camera;
  for (int k = 0; k < in.window_count; ++k) {
    const Window& win = in.windows[k];
    for (int v = win.v_begin; v < win.v_end; ++v) {
      const double wv = win.wv[v - win.v_begin], dwv = win.dwv[v - win.v_begin];
      for (int u = win.u_begin; u < win.u_end; ++u) {
        const double wu = win.wu[u - win.u_begin];
        Pixel p{u, v, (u - cam.u0) / cam.px, (v - cam.v0) / cam.py, 1.0 / depthAt(in.depth, u, v), wu * wv,
                win.dwu[u - win.u_begin] * wv * cam.px, wu * dwv * cam.py};
        visit(k, p);
      }
    }
  }
}

inline double currentAt(const JointHistogramInput& in, int u, int v) {
  const std::ptrdiff_t i = static_cast<std::ptrdiff_t>(v) * in.current.stride + u;
  return in.float_current ? in.float_current[i] : in.current.data[i];
}

inline PixelGradient imageGradient(const JointHistogramInput& in, int u, int v) {
  const std::uint8_t* g = in.gradient_image ? in.gradient_image : in.current.data;
  const std::ptrdiff_t stride = in.gradient_image ? in.gradient_stride : in.current.stride;
  return gradientAt(g, stride, u, v, in.gradient);
}

}  // namespace

void jointHistogramPassScalar(const JointHistogramInput& in, double* table) {
  std::fill(table, table + jointTableSize(in), 0.0);
  const int nb = miBinCount(in.bins);
  const std::size_t bb = static_cast<std::size_t>(nb) * nb;
  const double s = (in.bins - 1) / 255.0;
  const Intrinsics& cam = in.camera;
  forEachPixel(in, [&](int k, const Pixel& p) {
    double* P = table + jointTableStride(in.bins) * k;
    double* D = P + bb;
    const Footprint fc = footprint(currentAt(in, p.u, p.v) * s, in.bins, in.order);
    const double dstar = in.desired.data[static_cast<std::ptrdiff_t>(p.v) * in.desired.stride + p.u];
    const Footprint fd = footprint(dstar * s, in.bins, in.order);
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) P[(fc.row + a) * nb + fd.row + b] += p.w * fc.s[a].phi * fd.s[b].phi;
    if (!in.derivatives) return;
    if (in.form == JacobianForm::spline) {
      const PixelGradient g = imageGradient(in, p.u, p.v);
      double li[6];
      luminanceRow(g.du * cam.px, g.dv * cam.py, p.x, p.y, p.iz, li);
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
          const double c = p.w * fc.s[a].d1 * s * fd.s[b].phi;
          double* row = D + ((fc.row + a) * nb + fd.row + b) * 6;
          for (int j = 0; j < 6; ++j) row[j] += c * li[j];
        }
      return;
    }
    // docs/derivation.md [mi-kernel-weight]: c_b = Gx_b Lx + Gy_b Ly + w psi_b div(L),
    // Gx_b = psi_b dw/dx + w psi'_b s I*_x (and y alike), psi_b = phi(Ibar* - j_b).
    const PixelGradient gd = gradientAt(in.desired.data, in.desired.stride, p.u, p.v, in.gradient);
    const double dx = gd.du * cam.px * s, dy = gd.dv * cam.py * s;
    double izx = 0, izy = 0;
    if (in.depth.data) {
      izx = 0.5 * (1.0 / depthAt(in.depth, p.u + 1, p.v) - 1.0 / depthAt(in.depth, p.u - 1, p.v)) * cam.px;
      izy = 0.5 * (1.0 / depthAt(in.depth, p.u, p.v + 1) - 1.0 / depthAt(in.depth, p.u, p.v - 1)) * cam.py;
    }
    const double x = p.x, y = p.y, iz = p.iz;
    const double div[6] = {-izx, -izy, 2 * iz + x * izx + y * izy, 3 * y, -3 * x, 0};
    for (int b = 0; b < 4; ++b) {
      const double psi = fd.s[b].phi, dpsi = fd.s[b].d1;
      const double Gx = psi * p.gx + p.w * dpsi * dx, Gy = psi * p.gy + p.w * dpsi * dy, wd = p.w * psi;
      double c[6];
      joint_detail::kernelWeight(Gx, Gy, wd, x, y, iz, div, c);
      for (int a = 0; a < 4; ++a) {
        double* row = D + ((fc.row + a) * nb + fd.row + b) * 6;
        for (int j = 0; j < 6; ++j) row[j] += fc.s[a].phi * c[j];
      }
    }
  });
}

void jointCurvaturePassScalar(const JointHistogramInput& in, const double* weights, double* out) {
  std::fill(out, out + static_cast<std::size_t>(in.window_count) * kCurvatureColumns, 0.0);
  const int nb = miBinCount(in.bins);
  const double s = (in.bins - 1) / 255.0;
  const Intrinsics& cam = in.camera;
  forEachPixel(in, [&](int k, const Pixel& p) {
    const double* t = weights + static_cast<std::size_t>(nb) * nb * k;
    const Footprint fc = footprint(currentAt(in, p.u, p.v) * s, in.bins, in.order);
    const double dstar = in.desired.data[static_cast<std::ptrdiff_t>(p.v) * in.desired.stride + p.u];
    const Footprint fd = footprint(dstar * s, in.bins, in.order);
    double c = 0;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) c += fc.s[a].d2 * fd.s[b].phi * t[(fc.row + a) * nb + fd.row + b];
    const PixelGradient g = imageGradient(in, p.u, p.v);
    double li[6];
    luminanceRow(g.du * cam.px, g.dv * cam.py, p.x, p.y, p.iz, li);
    c *= p.w * s * s;
    double* o = out + static_cast<std::size_t>(k) * kCurvatureColumns;
    int n = 0;
    for (int r = 0; r < 6; ++r)
      for (int q = r; q < 6; ++q) o[n++] += c * li[r] * li[q];
  });
}

}  // namespace histvs::kernels
