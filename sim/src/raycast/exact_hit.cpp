#include "exact_hit.hpp"

#include <algorithm>
#include <cmath>

namespace histvs::sim {
namespace {

// Face f of a box has its normal along axis f / 2, on the + side for even f.
// A plane is face 4 with zero half depth: the rectangle z = 0.
struct Face {
  int axis, b, c;
  double offset;
};

Face faceOf(const SurfaceData& s, unsigned prim) {
  const int f = s.kind == SurfaceKind::plane ? 4 : static_cast<int>(prim / 2);
  const int a = f / 2;
  return {a, (a + 1) % 3, (a + 2) % 3, (f % 2 == 0 ? 1.0 : -1.0) * s.half[a]};
}

void triangleHit(const SurfaceData& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_fallback,
                 ExactHit& h) {
  const auto& tri = s.triangles[h.prim];
  const Eigen::Vector3d& v0 = s.vertices[tri[0]];
  const Eigen::Vector3d e1 = s.vertices[tri[1]] - v0, e2 = s.vertices[tri[2]] - v0;
  // Moeller-Trumbore, without the inside test: Embree already chose the
  // triangle, and a ray through a shared edge is equally right on either side.
  const Eigen::Vector3d pv = d.cross(e2);
  const double det = e1.dot(pv);
  const Eigen::Vector3d tv = o - v0;
  const Eigen::Vector3d qv = tv.cross(e1);
  const double t = e2.dot(qv) / det;
  if (std::isfinite(t) && t > 0) {
    h.t = t;
    h.b1 = tv.dot(pv) / det;
    h.b2 = d.dot(qv) / det;
  } else {
    h.t = t_fallback;
  }
  h.p = o + h.t * d;
  h.n = e1.cross(e2).normalized();
}

void sphereHit(const SurfaceData& s, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_embree,
               ExactHit& h) {
  // |o + t d|^2 = r^2 with the centre at the origin, solved without
  // cancellation; the root nearer Embree's is the one it found (the near one
  // from outside, the far one from inside).
  const double r = s.half.x();
  const double a = d.squaredNorm(), b = o.dot(d), c = o.squaredNorm() - r * r;
  const double disc = std::max(b * b - a * c, 0.0);
  const double q = -(b + std::copysign(std::sqrt(disc), b));
  double t = t_embree;
  if (q != 0) {
    const double t1 = q / a, t2 = c / q;
    t = std::abs(t1 - t_embree) < std::abs(t2 - t_embree) ? t1 : t2;
  }
  h.t = t;
  h.p = o + t * d;
  h.n = h.p / r;
}

}  // namespace

bool rectangleHit(const SurfaceData& s, unsigned prim, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                  ExactHit& h) {
  const Face f = faceOf(s, prim);
  const double t = (f.offset - o[f.axis]) / d[f.axis];
  if (!(t > 0) || !std::isfinite(t)) return false;
  h.t = t;
  h.prim = prim;
  h.p = o + t * d;
  h.p[f.axis] = f.offset;
  h.n = Eigen::Vector3d::Unit(f.axis);
  return std::abs(h.p[f.b]) <= s.half[f.b] && std::abs(h.p[f.c]) <= s.half[f.c];
}

void exactHit(const SurfaceData& s, unsigned prim, const Eigen::Vector3d& origin_world,
              const Eigen::Vector3d& dir_world, float t_embree, ExactHit& h) {
  const Eigen::Vector3d o = s.surface_from_world * origin_world;
  const Eigen::Vector3d d = s.surface_from_world.linear() * dir_world;
  h.prim = prim;
  switch (s.kind) {
    case SurfaceKind::plane:
    case SurfaceKind::box:
      // The intersection filter accepted this hit, so it exists in double.
      rectangleHit(s, prim, o, d, h);
      break;
    case SurfaceKind::sphere:
      sphereHit(s, o, d, t_embree, h);
      break;
    case SurfaceKind::heightfield: {
      triangleHit(s, o, d, t_embree, h);
      // The relief's own normal, not the facet's, for smooth shading.
      const double k = s.wavenumber, a = s.amplitude;
      const double sx = std::sin(k * h.p.x()), cx = std::cos(k * h.p.x());
      const double sy = std::sin(k * h.p.y()), cy = std::cos(k * h.p.y());
      h.n = Eigen::Vector3d(-a * k * cx * sy, -a * k * sx * cy, 1.0).normalized();
      break;
    }
    case SurfaceKind::mesh:
      triangleHit(s, o, d, t_embree, h);
      break;
  }
}

}  // namespace histvs::sim
