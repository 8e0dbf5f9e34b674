#include "texture_mapping.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace histvs::sim {
namespace {

// Bilinear, texel centres at integer coordinates, clamped at the edges: the
// planar renderer's sampling, so that uv-mapped planes match it.
double sampleClamped(const cv::Mat& t, double tu, double tv) {
  const int w = t.cols, h = t.rows;
  tu = std::clamp(tu, 0.0, w - 1.0);
  tv = std::clamp(tv, 0.0, h - 1.0);
  const int u0 = std::min(static_cast<int>(tu), w - 2), v0 = std::min(static_cast<int>(tv), h - 2);
  const double a = tu - u0, b = tv - v0;
  const std::uint8_t* r0 = t.ptr<std::uint8_t>(v0);
  const std::uint8_t* r1 = t.ptr<std::uint8_t>(v0 + 1);
  return (1 - b) * ((1 - a) * r0[u0] + a * r0[u0 + 1]) + b * ((1 - a) * r1[u0] + a * r1[u0 + 1]);
}

// floor(x) modulo n in 0..n-1, computed in double so that coordinates far
// beyond the range of an integer (a tiny texture scale) stay defined.
int wrap(double floored, int n) {
  const double m = floored - n * std::floor(floored / n);
  return std::clamp(static_cast<int>(m), 0, n - 1);
}

// Bilinear on the image repeated in both directions, for the projections.
double sampleRepeated(const cv::Mat& t, double tu, double tv) {
  const double fu = std::floor(tu), fv = std::floor(tv);
  const double a = tu - fu, b = tv - fv;
  const int u0 = wrap(fu, t.cols), u1 = u0 + 1 == t.cols ? 0 : u0 + 1;
  const int v0 = wrap(fv, t.rows), v1 = v0 + 1 == t.rows ? 0 : v0 + 1;
  const std::uint8_t* r0 = t.ptr<std::uint8_t>(v0);
  const std::uint8_t* r1 = t.ptr<std::uint8_t>(v1);
  return (1 - b) * ((1 - a) * r0[u0] + a * r0[u1]) + b * ((1 - a) * r1[u0] + a * r1[u1]);
}

// The image centred on the origin of the (x, y) plane, square texels.
double projected(const SurfaceData& s, const cv::Mat& t, double x, double y) {
  return sampleRepeated(t, x * s.texels_per_m + 0.5 * t.cols - 0.5, y * s.texels_per_m + 0.5 * t.rows - 0.5);
}

// The whole image stretched once over the rectangle [-hx, hx] x [-hy, hy].
double stretched(const cv::Mat& t, double x, double y, double hx, double hy) {
  return sampleClamped(t, (x + hx) * (t.cols / (2 * hx)) - 0.5, (y + hy) * (t.rows / (2 * hy)) - 0.5);
}

double uvMapped(const SurfaceData& s, const cv::Mat& t, const ExactHit& h) {
  switch (s.kind) {
    case SurfaceKind::plane:
    case SurfaceKind::heightfield:
      return stretched(t, h.p.x(), h.p.y(), s.half.x(), s.half.y());
    case SurfaceKind::box: {
      const int a = static_cast<int>(h.prim / 4), b = (a + 1) % 3, c = (a + 2) % 3;
      return stretched(t, h.p[b], h.p[c], s.half[b], s.half[c]);
    }
    case SurfaceKind::sphere: {
      // Longitude around z across the image, latitude from the +z pole down.
      const Eigen::Vector3d n = h.p.normalized();
      const double lon = 0.5 + std::atan2(n.y(), n.x()) / (2 * std::numbers::pi);
      const double lat = std::acos(std::clamp(n.z(), -1.0, 1.0)) / std::numbers::pi;
      return sampleClamped(t, lon * t.cols - 0.5, lat * t.rows - 0.5);
    }
    case SurfaceKind::mesh: {
      const Eigen::Vector2d* uv = &s.corner_uv[3 * static_cast<std::size_t>(h.prim)];
      const Eigen::Vector2d q = (1 - h.b1 - h.b2) * uv[0] + h.b1 * uv[1] + h.b2 * uv[2];
      // OBJ texture coordinates have v up, image rows go down.
      return sampleClamped(t, q.x() * t.cols - 0.5, (1 - q.y()) * t.rows - 0.5);
    }
  }
  return 0;
}

}  // namespace

double albedo(const SurfaceData& s, const ExactHit& h) { return albedo(s, *s.texture, h); }

double albedo(const SurfaceData& s, const cv::Mat& t, const ExactHit& h) {
  switch (s.mapping) {
    case TextureMapping::uv:
      return uvMapped(s, t, h);
    case TextureMapping::planar:
      return projected(s, t, h.p.x(), h.p.y());
    case TextureMapping::triplanar: {
      // Each axis' projection weighted by the normal's component to the
      // fourth power: sharp transitions without visible seams.
      const Eigen::Array3d w = h.n.cwiseAbs().array().square().square();
      return (w[0] * projected(s, t, h.p.y(), h.p.z()) + w[1] * projected(s, t, h.p.z(), h.p.x()) +
              w[2] * projected(s, t, h.p.x(), h.p.y())) /
             w.sum();
    }
  }
  return 0;
}

}  // namespace histvs::sim
