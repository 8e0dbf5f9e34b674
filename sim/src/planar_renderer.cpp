#include "histvs_sim/planar_renderer.hpp"

#include <cmath>

#include "histvs/error.hpp"

namespace histvs::sim {

void PlanarScene::validate() const {
  if (texture.empty()) detail::fail("The scene's texture is empty.");
  if (texture.type() != CV_8UC1) detail::fail("The scene's texture must be 8-bit grey (CV_8UC1), got type ", texture.type(), ".");
  if (!(std::isfinite(width_m) && width_m > 0)) detail::fail("Plane width must be finite and positive, got ", width_m, " m.");
  if (!(std::isfinite(height_m) && height_m > 0)) detail::fail("Plane height must be finite and positive, got ", height_m, " m.");
}

void RenderOptions::validate() const {
  if (supersampling < 1 || supersampling > 16) detail::fail("Supersampling must be in 1..16, got ", supersampling, ".");
  if (background < 0 || background > 255) detail::fail("Background grey level must be in 0..255, got ", background, ".");
}

namespace {

// Bilinear sample with texel centres at integer coordinates, clamped at the
// texture's edges.
inline double sampleBilinear(const cv::Mat& t, double tu, double tv) {
  const int w = t.cols, h = t.rows;
  tu = std::clamp(tu, 0.0, w - 1.0);
  tv = std::clamp(tv, 0.0, h - 1.0);
  const int u0 = std::min(static_cast<int>(tu), w - 2), v0 = std::min(static_cast<int>(tv), h - 2);
  const double a = tu - u0, b = tv - v0;
  const std::uint8_t* r0 = t.ptr<std::uint8_t>(v0);
  const std::uint8_t* r1 = t.ptr<std::uint8_t>(v0 + 1);
  return (1 - b) * ((1 - a) * r0[u0] + a * r0[u0 + 1]) + b * ((1 - a) * r1[u0] + a * r1[u0 + 1]);
}

}  // namespace

void renderPlanar(const PlanarScene& scene, const Pose& cMo, const CameraParameters& cam, int width, int height,
                  const RenderOptions& options, Rendering& out) {
  scene.validate();
  cam.validate();
  options.validate();
  if (width <= 0 || height <= 0) detail::fail("Image size must be positive, got ", width, " x ", height, ".");
  if (!cMo.matrix().allFinite()) detail::fail("The camera pose is not finite.");
  out.image.create(height, width, CV_8UC1);
  out.depth.create(height, width, CV_32FC1);
  out.uncovered = 0;

  // Plane in the camera frame: normal n and origin o. A ray d = (x, y, 1)
  // meets it at t = (n.o) / (n.d), depth Z = t, and the object-frame point
  // X = R^T (t d - o), with R^T d affine in (x, y).
  const Eigen::Matrix3d R = cMo.linear();
  const Eigen::Vector3d o = cMo.translation();
  const Eigen::Vector3d n = R.col(2);
  const double no = n.dot(o);
  const Eigen::Vector3d Rto = R.transpose() * o;
  const double half_w = 0.5 * scene.width_m, half_h = 0.5 * scene.height_m;
  const double sx = scene.texture.cols / scene.width_m, sy = scene.texture.rows / scene.height_m;
  const int k = options.supersampling;

  // Returns the depth along the ray through (u, v), 0 if it sees no texture,
  // and the sampled grey level in `grey`.
  auto trace = [&](double u, double v, double& grey) -> double {
    const Eigen::Vector3d d((u - cam.u0) / cam.px, (v - cam.v0) / cam.py, 1.0);
    const double nd = n.dot(d);
    if (std::abs(nd) < 1e-12) return 0.0;
    const double t = no / nd;
    if (!(t > 0) || !std::isfinite(t)) return 0.0;
    const Eigen::Vector3d X = t * (R.transpose() * d) - Rto;
    if (std::abs(X.x()) > half_w || std::abs(X.y()) > half_h) return 0.0;
    grey = sampleBilinear(scene.texture, (X.x() + half_w) * sx - 0.5, (X.y() + half_h) * sy - 0.5);
    return t;
  };

  for (int v = 0; v < height; ++v) {
    std::uint8_t* irow = out.image.ptr<std::uint8_t>(v);
    float* drow = out.depth.ptr<float>(v);
    for (int u = 0; u < width; ++u) {
      double grey = 0;
      const double z = trace(u, v, grey);
      drow[u] = static_cast<float>(z);
      if (z == 0.0) ++out.uncovered;
      double acc = 0;
      if (k == 1) {
        acc = z > 0 ? grey : options.background;
      } else {
        for (int j = 0; j < k; ++j)
          for (int i = 0; i < k; ++i) {
            double g = 0;
            acc += trace(u + (i + 0.5) / k - 0.5, v + (j + 0.5) / k - 0.5, g) > 0 ? g : options.background;
          }
        acc /= k * k;
      }
      irow[u] = static_cast<std::uint8_t>(std::lround(std::clamp(acc, 0.0, 255.0)));
    }
  }
}

}  // namespace histvs::sim
