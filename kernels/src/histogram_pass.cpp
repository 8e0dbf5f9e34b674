#include "histvs_kernels/histogram_pass.hpp"

#include <algorithm>
#include <cmath>

#include "histvs_kernels/gradient.hpp"

namespace histvs::kernels {

namespace {

struct Base {
  int i0;
  double f;
};

// docs/derivation.md [floor-convention]. The fraction is not clamped, so a
// non-integer image outside [0, 255] extrapolates linearly: the derivative
// stays the right derivative everywhere.
inline Base baseBin(double intensity, double scale, int bins) {
  const double ibar = intensity * scale;
  const int i0 = std::clamp(static_cast<int>(std::floor(ibar)), 0, bins - 2);
  return {i0, ibar - i0};
}

inline double depthAt(const Depth& d, int u, int v) {
  return d.data ? d.data[static_cast<std::ptrdiff_t>(v) * d.stride + u] : d.constant_z;
}

template <class Pixel>
void pass(const HistogramPassInput& in, const Pixel* pixels, double* table) {
  const int cols = tableColumns(in.form);
  std::fill(table, table + tableSize(in), 0.0);
  const double scale = (in.bins - 1) / 255.0;
  const Intrinsics& cam = in.camera;

  for (int k = 0; k < in.window_count; ++k) {
    const Window& win = in.windows[k];
    double* t = table + static_cast<std::size_t>(k) * in.bins * cols;
    for (int v = win.v_begin; v < win.v_end; ++v) {
      const double wv = win.wv[v - win.v_begin];
      const double dwv = win.dwv[v - win.v_begin];
      const double y = (v - cam.v0) / cam.py;
      for (int u = win.u_begin; u < win.u_end; ++u) {
        const double wu = win.wu[u - win.u_begin];
        const double w = wu * wv;
        const std::ptrdiff_t idx = static_cast<std::ptrdiff_t>(v) * in.image.stride + u;
        const double intensity = pixels[idx];
        const Base b = baseBin(intensity, scale, in.bins);
        double* row = t + static_cast<std::size_t>(b.i0) * cols;
        row[0] += w;
        row[1] += w * b.f;

        const double x = (u - cam.u0) / cam.px;
        const double iz = 1.0 / depthAt(in.depth, u, v);
        if (in.form == JacobianForm::spline) {
          // docs/derivation.md [luminance-interaction]: L_I = -(Ix Lx + Iy Ly), gradients in normalised units.
          const PixelGradient g = gradientAt(pixels, in.image.stride, u, v, in.gradient);
          const double ix = g.du * cam.px, iy = g.dv * cam.py;
          const double li[6] = {ix * iz,
                                iy * iz,
                                -(x * ix + y * iy) * iz,
                                -x * y * ix - (1 + y * y) * iy,
                                (1 + x * x) * ix + x * y * iy,
                                -y * ix + x * iy};
          for (int j = 0; j < 6; ++j) row[2 + j] += w * li[j];
        } else {
          // docs/derivation.md [kernel-weight]: c = dw/dx Lx + dw/dy Ly + w div(L),
          // with the grad(1/Z) terms of [divergence] when the depth varies.
          const double gx = win.dwu[u - win.u_begin] * wv * cam.px;
          const double gy = wu * dwv * cam.py;
          double izx = 0, izy = 0;
          if (in.depth.data) {
            izx = 0.5 * (1.0 / depthAt(in.depth, u + 1, v) - 1.0 / depthAt(in.depth, u - 1, v)) * cam.px;
            izy = 0.5 * (1.0 / depthAt(in.depth, u, v + 1) - 1.0 / depthAt(in.depth, u, v - 1)) * cam.py;
          }
          const double c[6] = {-gx * iz - w * izx,
                               -gy * iz - w * izy,
                               (gx * x + gy * y) * iz + w * (2 * iz + x * izx + y * izy),
                               gx * x * y + gy * (1 + y * y) + 3 * w * y,
                               -gx * (1 + x * x) - gy * x * y - 3 * w * x,
                               gx * y - gy * x};
          for (int j = 0; j < 6; ++j) {
            row[2 + j] += c[j];
            row[8 + j] += b.f * c[j];
          }
        }
      }
    }
  }
}

}  // namespace

void histogramPassScalar(const HistogramPassInput& in, double* table) {
  if (in.float_image)
    pass(in, in.float_image, table);
  else
    pass(in, in.image.data, table);
}

}  // namespace histvs::kernels
