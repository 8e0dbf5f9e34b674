// Compiled with -fno-math-errno (sim/CMakeLists.txt): sqrt of a squared
// norm never sets errno, and without the errno branch the Lambertian loop
// vectorises.
#include "planar_shading.hpp"

#include <algorithm>
#include <cmath>

namespace histvs::sim {

// AVX2 where the CPU has it: four lanes; no FMA, so either clone rounds
// every operation alike and the images do not depend on the CPU.
__attribute__((target_clones("avx2", "default"))) void shadeRun(const Lit& l, const Eigen::Vector3d& n, double no, const CameraParameters& cam, double v, double u_first,
              double du, int first, int last, double* grey) {
  const double y = (v - cam.v0) / cam.py;
  const double x0 = (u_first - cam.u0) / cam.px, dx = du / cam.px;
  const double dn = n.y() * y + n.z(), nx = n.x();
  const double sx = l.normal.x(), sy = l.normal.y(), sz = l.normal.z();
  const double lx = l.light.position.x(), ly = l.light.position.y(), lz = l.light.position.z();
  const double a = l.light.ambient, b = 1 - l.light.ambient, power = l.light.power;
  const double ks = 255 * l.material.ks, shininess = l.material.shininess;
  if (!l.disc && !(ks > 0)) {
    for (int m = first; m < last; ++m) {
      const double x = x0 + m * dx, z = no / (nx * x + dn);
      const double tx = lx - z * x, ty = ly - z * y, tz = lz - z;
      const double r2 = tx * tx + ty * ty + tz * tz, ir = 1 / std::sqrt(r2);
      // max(0, n.l): a point facing away keeps the ambient part only.
      const double cos_l = std::max((sx * tx + sy * ty + sz * tz) * ir, 0.0);
      grey[m] *= a + b * power * ir * ir * cos_l;
    }
    return;
  }
  for (int m = first; m < last; ++m) {
    const double x = x0 + m * dx, z = no / (nx * x + dn);
    const double px = z * x, py = z * y, pz = z;
    const double tx = lx - px, ty = ly - py, tz = lz - pz;
    const double r2 = tx * tx + ty * ty + tz * tz, ir = 1 / std::sqrt(r2);
    const double cos_l = (sx * tx + sy * ty + sz * tz) * ir;
    if (!(cos_l > 0) ||
        (l.disc && discBlocks(l.disc_centre, l.disc_normal, l.disc_radius, {px, py, pz}, l.light.position))) {
      grey[m] *= a;
      continue;
    }
    const double e = power * ir * ir;
    double specular = 0;
    if (ks > 0) {
      // h = l + v, v = -p / |p|.
      const double ip = 1 / std::sqrt(px * px + py * py + pz * pz);
      const double hx = tx * ir - px * ip, hy = ty * ir - py * ip, hz = tz * ir - pz * ip;
      const double h2 = hx * hx + hy * hy + hz * hz;
      const double hn = h2 > 0 ? std::max(0.0, (sx * hx + sy * hy + sz * hz) / std::sqrt(h2)) : 0.0;
      specular = ks * e * std::exp(shininess * std::log(hn));  // hn^s, 0 at hn = 0; cheaper than pow
    }
    grey[m] = grey[m] * (a + b * e * cos_l) + specular;
  }
}

}  // namespace histvs::sim
