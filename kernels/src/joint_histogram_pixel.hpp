#pragma once
// Per-pixel helpers shared by the joint-histogram reference and its
// vectorised pass (docs/derivation.md section 13).
#include <algorithm>
#include <cmath>
#include <cstddef>

#include "histvs_kernels/joint_histogram.hpp"

namespace histvs::kernels::joint_detail {

// docs/derivation.md [mi-bins]: the base bin i0 = floor(Ibar) (at most
// Nc - 2, so that Ibar = Nc - 1 keeps f = 1) and the four bins i0 - 1 ..
// i0 + 2 it reaches, stored at rows i0 .. i0 + 3.
struct Footprint {
  int row = 0;        // stored index of bin i0 - 1
  SplineValue s[4];   // phi(Ibar - i) for i = i0 - 1 .. i0 + 2
};

inline Footprint footprint(double ibar, int bins, int order) {
  Footprint fp;
  const int i0 = std::clamp(static_cast<int>(std::floor(ibar)), 0, bins - 2);
  fp.row = i0;
  const double f = ibar - i0;
  for (int q = 0; q < 4; ++q) fp.s[q] = bspline(order, f + 1 - q);
  return fp;
}

inline double depthAt(const Depth& d, int u, int v) {
  return d.data ? d.data[static_cast<std::ptrdiff_t>(v) * d.stride + u] : d.constant_z;
}

// docs/derivation.md [luminance-interaction]: L_I = -(Ix Lx + Iy Ly).
inline void luminanceRow(double ix, double iy, double x, double y, double iz, double* li) {
  li[0] = ix * iz;
  li[1] = iy * iz;
  li[2] = -(x * ix + y * iy) * iz;
  li[3] = -x * y * ix - (1 + y * y) * iy;
  li[4] = (1 + x * x) * ix + x * y * iy;
  li[5] = -y * ix + x * iy;
}

// docs/derivation.md [mi-kernel-weight]: the six components of c_j from
// Gx_j, Gy_j and w psi_j, with div the divergence of [divergence].
inline void kernelWeight(double Gx, double Gy, double wd, double x, double y, double iz, const double* div,
                         double* c) {
  c[0] = -Gx * iz + wd * div[0];
  c[1] = -Gy * iz + wd * div[1];
  c[2] = (Gx * x + Gy * y) * iz + wd * div[2];
  c[3] = Gx * x * y + Gy * (1 + y * y) + wd * div[3];
  c[4] = -Gx * (1 + x * x) - Gy * x * y + wd * div[4];
  c[5] = Gx * y - Gy * x;
}

}  // namespace histvs::kernels::joint_detail
