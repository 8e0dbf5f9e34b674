#include "histvs_kernels/zncc_pass.hpp"

#include <algorithm>

#include "histvs_kernels/gradient.hpp"

namespace histvs::kernels {

void znccPassScalar(const ZnccPassInput& in, double* sums) {
  std::fill(sums, sums + static_cast<std::ptrdiff_t>(in.tile_count) * kZnccSums, 0.0);
  const Intrinsics& cam = in.camera;
  for (int t = 0; t < in.tile_count; ++t) {
    const Tile& tile = in.tiles[t];
    double* s = sums + static_cast<std::ptrdiff_t>(t) * kZnccSums;
    for (int v = tile.v_begin; v < tile.v_end; ++v) {
      const double y = (v - cam.v0) / cam.py;
      const std::uint8_t* cur = in.current.data + static_cast<std::ptrdiff_t>(v) * in.current.stride;
      const std::uint8_t* des = in.desired.data + static_cast<std::ptrdiff_t>(v) * in.desired.stride;
      for (int u = tile.u_begin; u < tile.u_end; ++u) {
        if (cur[u] < in.valid_low || cur[u] > in.valid_high || des[u] < in.valid_low || des[u] > in.valid_high)
          continue;
        const double x = (u - cam.u0) / cam.px;
        const double z = in.depth.data ? in.depth.data[static_cast<std::ptrdiff_t>(v) * in.depth.stride + u]
                                       : in.depth.constant_z;
        const double iz = 1.0 / z;
        const PixelGradient g = gradientAt(in.gradient_image.data, in.gradient_image.stride, u, v, in.gradient);
        const double ix = g.du * cam.px, iy = g.dv * cam.py;
        const double l[6] = {ix * iz,
                             iy * iz,
                             -(x * ix + y * iy) * iz,
                             -x * y * ix - (1 + y * y) * iy,
                             (1 + x * x) * ix + x * y * iy,
                             -y * ix + x * iy};
        const double i = cur[u], dd = des[u];
        s[kZnccCount] += 1;
        s[kZnccSumI] += i;
        s[kZnccSumII] += i * i;
        s[kZnccSumD] += dd;
        s[kZnccSumDD] += dd * dd;
        s[kZnccSumID] += i * dd;
        int k = kZnccSumLL;
        for (int a = 0; a < 6; ++a) {
          s[kZnccSumL + a] += l[a];
          s[kZnccSumIL + a] += i * l[a];
          s[kZnccSumDL + a] += dd * l[a];
          for (int b = a; b < 6; ++b) s[k++] += l[a] * l[b];
        }
        if (in.plane) {
          const double pu = tileU(tile, u), pv = tileV(tile, v);
          s[kZnccSumU] += pu;
          s[kZnccSumV] += pv;
          s[kZnccSumUU] += pu * pu;
          s[kZnccSumUV] += pu * pv;
          s[kZnccSumVV] += pv * pv;
          s[kZnccSumUI] += pu * i;
          s[kZnccSumVI] += pv * i;
          s[kZnccSumUD] += pu * dd;
          s[kZnccSumVD] += pv * dd;
          for (int a = 0; a < 6; ++a) {
            s[kZnccSumUL + a] += pu * l[a];
            s[kZnccSumVL + a] += pv * l[a];
          }
        }
      }
    }
  }
}

}  // namespace histvs::kernels
