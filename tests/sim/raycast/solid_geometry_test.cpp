// Boxes and spheres: depth and object ids against ray intersections computed
// here independently, in double precision, on every pixel.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "histvs_sim/raycast/raycast_renderer.hpp"
#include "histvs_sim/raycast/scene_presets.hpp"
#include "raycast_test_support.hpp"

namespace histvs::test {
namespace {

constexpr double kMiss = std::numeric_limits<double>::infinity();

// Slab test in the box's frame; the nearest positive ray parameter or kMiss.
double rayBox(const sim::Surface& b, const Eigen::Vector3d& o_world, const Eigen::Vector3d& d_world) {
  const Pose sMw = b.world_from_surface.inverse();
  const Eigen::Vector3d o = sMw * o_world, d = sMw.linear() * d_world;
  const Eigen::Vector3d h(0.5 * b.width_m, 0.5 * b.height_m, 0.5 * b.depth_m);
  double lo = -kMiss, hi = kMiss;
  for (int a = 0; a < 3; ++a) {
    const double t1 = (-h[a] - o[a]) / d[a], t2 = (h[a] - o[a]) / d[a];
    lo = std::max(lo, std::min(t1, t2));
    hi = std::min(hi, std::max(t1, t2));
  }
  if (lo > hi || hi <= 0) return kMiss;
  return lo > 0 ? lo : hi;
}

double raySphere(const sim::Surface& s, const Eigen::Vector3d& o_world, const Eigen::Vector3d& d) {
  const Eigen::Vector3d oc = o_world - s.world_from_surface.translation();
  const double a = d.squaredNorm(), b = oc.dot(d), c = oc.squaredNorm() - s.radius_m * s.radius_m;
  const double disc = b * b - a * c;
  if (disc < 0) return kMiss;
  const double t = (-b - std::sqrt(disc)) / a;
  return t > 0 ? t : kMiss;
}

TEST(RaycastSolids, BoxAndSphereDepthAndIdsMatchAnalyticIntersections) {
  sim::SceneDescription d;
  sim::Surface box;
  box.kind = sim::SurfaceKind::box;
  box.id = 7;
  box.width_m = 0.12;
  box.height_m = 0.08;
  box.depth_m = 0.1;
  box.world_from_surface = pose(0.05, -0.02, 0.0, 0.3, 0.5, 0.2);
  sim::Surface ball;
  ball.kind = sim::SurfaceKind::sphere;
  ball.id = 42;
  ball.radius_m = 0.05;
  ball.world_from_surface = translation(-0.08, 0.03, 0.02);
  ball.texture.mapping = sim::TextureMapping::triplanar;
  ball.texture.scale_m = 0.05;
  d.surfaces = {box, ball};
  const sim::RaycastScene scene(d);

  const CameraParameters cam{386, 386, 160, 120};
  const Pose cMo = pose(0.01, 0.0, 0.5, 0.1, -0.2, 0.0);
  sim::RaycastRendering out;
  sim::renderRaycast(scene, cMo, cam, 320, 240, {1, 0, 2}, out);

  const Pose wMc = cMo.inverse();
  long mismatched = 0, box_pixels = 0, ball_pixels = 0, empty = 0;
  double worst = 0;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      const Eigen::Vector3d dir = wMc.linear() * pixelRay(cam, u, v);
      const double tb = rayBox(box, wMc.translation(), dir), ts = raySphere(ball, wMc.translation(), dir);
      const double t = std::min(tb, ts);
      const int id = t == kMiss ? -1 : (tb < ts ? 7 : 42);
      const float z = out.depth.at<float>(v, u);
      if (out.object_id.at<int>(v, u) == -1) ++empty;
      if (id != out.object_id.at<int>(v, u)) {
        ++mismatched;
        continue;
      }
      if (id == -1) {
        EXPECT_EQ(z, 0.0f);
        continue;
      }
      (id == 7 ? box_pixels : ball_pixels)++;
      worst = std::max(worst, std::abs(z - t) / t);
    }
  // Only a sphere's silhouette is decided in single precision, and a ray
  // there is one Embree and double arithmetic may call differently.
  EXPECT_LE(mismatched, 3);
  EXPECT_GT(box_pixels, 2000);
  EXPECT_GT(ball_pixels, 2000);
  EXPECT_LT(worst, 1e-6);
  EXPECT_EQ(out.uncovered, empty);
}

TEST(RaycastSolids, PlaneWithObjectPresetHasTheDocumentedIds) {
  sim::PlaneWithObjectOptions o;
  o.plane_texture = {};
  for (const sim::ObjectShape shape : {sim::ObjectShape::box, sim::ObjectShape::sphere}) {
    o.shape = shape;
    const sim::RaycastScene scene(sim::planeWithObject(o));
    const CameraParameters cam{386, 386, 160, 120};
    sim::RaycastRendering out;
    // From 1 m the plane fills a 320 x 240 view; from 3 m it does not.
    sim::renderRaycast(scene, translation(0, 0, 1.0), cam, 320, 240, {}, out);
    EXPECT_EQ(out.object_id.at<int>(120, 160), 1);
    EXPECT_EQ(out.object_id.at<int>(5, 5), 0);
    EXPECT_EQ(out.uncovered, 0);
    // The object's top is object_size nearer than the plane.
    EXPECT_NEAR(out.depth.at<float>(120, 160), 1.0 - o.object_size_m, 1e-6);
    EXPECT_NEAR(out.depth.at<float>(5, 5), 1.0, 1e-6);
    sim::renderRaycast(scene, translation(0, 0, 3.0), cam, 320, 240, {}, out);
    EXPECT_EQ(out.object_id.at<int>(2, 2), -1);
    EXPECT_EQ(out.depth.at<float>(2, 2), 0.0f);
    EXPECT_GT(out.uncovered, 0);
  }
}

}  // namespace
}  // namespace histvs::test
