#include "histvs_kernels/orientation_pass.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "histvs_kernels/gradient.hpp"

namespace histvs::kernels {

namespace {

inline double inverseDepth(const Depth& d, int u, int v) {
  return 1.0 / (d.data ? d.data[static_cast<std::ptrdiff_t>(v) * d.stride + u] : d.constant_z);
}

// The gradient in normalised units, (px dI/du, py dI/dv).
template <class Pixel>
inline void normalisedGradient(const OrientationPassInput& in, const Pixel* pixels, int u, int v, double& gx,
                               double& gy) {
  const PixelGradient g = gradientAt(pixels, in.image.stride, u, v, in.gradient);
  gx = g.du * in.camera.px;
  gy = g.dv * in.camera.py;
}

template <class Pixel>
void pass(const OrientationPassInput& in, const Pixel* pixels, double* table) {
  constexpr int cols = kOrientationColumns;
  std::fill(table, table + orientationTableSize(in), 0.0);
  const Intrinsics& cam = in.camera;
  const double* directions = orientationLevelDirections();
  for (int k = 0; k < in.window_count; ++k) {
    const Window& win = in.windows[k];
    double* t = table + static_cast<std::size_t>(k) * in.bins * cols;
    for (int v = win.v_begin; v < win.v_end; ++v) {
      const double wv = win.wv[v - win.v_begin], dwv = win.dwv[v - win.v_begin];
      const double y = (v - cam.v0) / cam.py;
      for (int u = win.u_begin; u < win.u_end; ++u) {
        const double wu = win.wu[u - win.u_begin], w = wu * wv;
        double gx, gy;
        normalisedGradient(in, pixels, u, v, gx, gy);
        const double m = std::hypot(gx, gy);
        if (m == 0) continue;  // no orientation, and no weight
        // docs/derivation.md [orientation-levels]: the angle's level, binned
        // at the level's angle, whose direction replaces the pixel's own.
        const int level = orientationLevel(gx, gy);
        const double tbar = static_cast<double>(level) * in.bins / kOrientationLevels;
        const int i0 = static_cast<int>(std::floor(tbar));
        const double f = tbar - i0;
        const double ex = directions[2 * level], ey = directions[2 * level + 1];  // perpendicular (-ey, ex)

        // The flow's Jacobian d[Lx; Ly]/d(x, y) at the pixel
        // (docs/derivation.md [flow-jacobian]).
        const double x = (u - cam.u0) / cam.px, iz = inverseDepth(in.depth, u, v);
        double izx = 0, izy = 0;
        if (in.depth.data) {
          izx = 0.5 * (inverseDepth(in.depth, u + 1, v) - inverseDepth(in.depth, u - 1, v)) * cam.px;
          izy = 0.5 * (inverseDepth(in.depth, u, v + 1) - inverseDepth(in.depth, u, v - 1)) * cam.py;
        }
        const double axx[6] = {-izx, 0, iz + x * izx, y, -2 * x, 0};
        const double axy[6] = {-izy, 0, x * izy, x, 0, 1};
        const double ayx[6] = {0, -izx, y * izx, 0, -y, -1};
        const double ayy[6] = {0, -izy, iz + y * izy, 2 * y, -x, 0};
        double alpha[6], beta[6];
        for (int j = 0; j < 6; ++j) {
          alpha[j] = ex * ex * axx[j] + ex * ey * (axy[j] + ayx[j]) + ey * ey * ayy[j];
          beta[j] = -ex * ey * axx[j] + ex * ex * axy[j] - ey * ey * ayx[j] + ex * ey * ayy[j];
        }
        double xs[6], rs[6];
        if (in.form == JacobianForm::kernel) {
          // docs/derivation.md [orientation-kernel-form], with c_k of [kernel-weight].
          const double cx = win.dwu[u - win.u_begin] * wv * cam.px, cy = wu * dwv * cam.py;
          const double c[6] = {-cx * iz - w * izx,
                               -cy * iz - w * izy,
                               (cx * x + cy * y) * iz + w * (2 * iz + x * izx + y * izy),
                               cx * x * y + cy * (1 + y * y) + 3 * w * y,
                               -cx * (1 + x * x) - cy * x * y - 3 * w * x,
                               cx * y - cy * x};
          for (int j = 0; j < 6; ++j) {
            xs[j] = m * (c[j] - w * alpha[j]);
            rs[j] = w * m * beta[j];
          }
        } else {
          // docs/derivation.md [orientation-spline-form]: the Hessian from
          // central differences of the gradient, symmetrised.
          double gxu1, gyu1, gxu0, gyu0, gxv1, gyv1, gxv0, gyv0;
          normalisedGradient(in, pixels, u + 1, v, gxu1, gyu1);
          normalisedGradient(in, pixels, u - 1, v, gxu0, gyu0);
          normalisedGradient(in, pixels, u, v + 1, gxv1, gyv1);
          normalisedGradient(in, pixels, u, v - 1, gxv0, gyv0);
          const double hxx = 0.5 * (gxu1 - gxu0) * cam.px, hyy = 0.5 * (gyv1 - gyv0) * cam.py;
          const double hxy = 0.25 * ((gxv1 - gxv0) * cam.py + (gyu1 - gyu0) * cam.px);
          const double hgx = hxx * ex + hxy * ey, hgy = hxy * ex + hyy * ey;     // H g
          const double hpx = -hxx * ey + hxy * ex, hpy = -hxy * ey + hyy * ex;  // H g_perp
          const double lx[6] = {-iz, 0, x * iz, x * y, -(1 + x * x), y};
          const double ly[6] = {0, -iz, y * iz, 1 + y * y, -x * y, -x};
          for (int j = 0; j < 6; ++j) {
            xs[j] = -w * (hgx * lx[j] + hgy * ly[j] + m * alpha[j]);
            rs[j] = w * (hpx * lx[j] + hpy * ly[j] + m * beta[j]);
          }
        }
        double* row = t + static_cast<std::size_t>(i0) * cols;
        row[0] += w * m;
        row[1] += w * m * f;
        for (int j = 0; j < 6; ++j) {
          row[2 + j] += xs[j];
          row[8 + j] += f * xs[j];
          row[14 + j] += rs[j];
        }
      }
    }
  }
}

}  // namespace

int orientationLevel(double gx, double gy) {
  const int level = static_cast<int>(std::floor(std::atan2(gy, gx) * (kOrientationLevels / (2 * M_PI)) + 0.5));
  return level < 0 ? level + kOrientationLevels : level % kOrientationLevels;
}

const double* orientationLevelDirections() {
  static const auto table = [] {
    std::array<double, 2 * kOrientationLevels> t;
    for (int l = 0; l < kOrientationLevels; ++l) {
      t[2 * l] = std::cos(2 * M_PI * l / kOrientationLevels);
      t[2 * l + 1] = std::sin(2 * M_PI * l / kOrientationLevels);
    }
    return t;
  }();
  return table.data();
}

void orientationPassScalar(const OrientationPassInput& in, double* table) {
  if (in.float_image)
    pass(in, in.float_image, table);
  else
    pass(in, in.image.data, table);
}

}  // namespace histvs::kernels
