// Lambertian shading under a world-fixed light, and independence of the
// result from the number of threads.
#include <gtest/gtest.h>

#include <cstring>
#include <opencv2/core.hpp>

#include "histvs_sim/raycast/raycast_renderer.hpp"
#include "histvs_sim/raycast/scene_presets.hpp"
#include "raycast_test_support.hpp"

namespace histvs::test {
namespace {

// Every surface kind but the mesh (which needs a file), overlapping in view.
sim::SceneDescription mixedScene() {
  sim::PlaneWithObjectOptions o;
  o.plane_texture = {};
  o.object_position_m = {-0.2, 0.1};
  sim::SceneDescription d = sim::planeWithObject(o);
  sim::Surface ball;
  ball.kind = sim::SurfaceKind::sphere;
  ball.id = 2;
  ball.radius_m = 0.1;
  ball.world_from_surface = translation(0.2, -0.1, -0.1);
  ball.texture = {sim::TextureKind::procedural, {}, 3, 320, 240, sim::TextureMapping::uv, 1.0};
  sim::Surface bumps;
  bumps.kind = sim::SurfaceKind::heightfield;
  bumps.id = 3;
  bumps.width_m = 0.4;
  bumps.height_m = 0.3;
  bumps.amplitude_m = 0.02;
  bumps.frequency_per_m = 8;
  bumps.world_from_surface = translation(0.15, 0.2, -0.03);
  bumps.texture.mapping = sim::TextureMapping::planar;
  bumps.texture.scale_m = 0.2;
  d.surfaces.push_back(ball);
  d.surfaces.push_back(bumps);
  return d;
}

bool identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && a.isContinuous() && b.isContinuous() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

TEST(RaycastShading, LambertianStaysBetweenAmbientAndAlbedo) {
  sim::SceneDescription d = mixedScene();
  const sim::RaycastScene unlit(d);
  d.light = sim::DirectionalLight{{0.4, -0.6, -1.0}, 0.25};
  const sim::RaycastScene lit(d);
  const CameraParameters cam{386, 386, 160, 120};
  const Pose cMo = pose(0, 0, 1.0, 0.15, -0.2, 0);
  sim::RaycastRendering a, l;
  sim::renderRaycast(unlit, cMo, cam, 320, 240, {1, 0, 0}, a);
  sim::renderRaycast(lit, cMo, cam, 320, 240, {1, 0, 0}, l);
  long darker = 0;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      const int albedo = a.image.at<std::uint8_t>(v, u), shaded = l.image.at<std::uint8_t>(v, u);
      EXPECT_LE(shaded, albedo);
      EXPECT_GE(shaded, 0.25 * albedo - 1);
      darker += shaded < albedo;
    }
  // The light changes shading, not geometry.
  EXPECT_GT(darker, 1000);
  EXPECT_TRUE(identical(a.depth, l.depth));
  EXPECT_TRUE(identical(a.object_id, l.object_id));
}

TEST(RaycastShading, ShadingOfASurfacePointDoesNotDependOnTheCamera) {
  // Brightness constancy: the point of the plane seen at the image centre
  // from two cameras keeps its grey level.
  sim::SceneDescription d;
  d.surfaces.push_back(plane(1.0, 0.8));
  d.light = sim::DirectionalLight{{0.5, 0.2, -1.0}, 0.3};
  const sim::RaycastScene scene(d);
  const CameraParameters cam{386, 386, 160, 120};
  sim::RaycastRendering r1, r2;
  sim::renderRaycast(scene, translation(0, 0, 0.6), cam, 320, 240, {}, r1);
  // Orbited about the world origin, which stays at the image centre.
  const Pose cMo = translation(0, 0, 0.6) * pose(0, 0, 0, 0.3, -0.4, 0.2);
  sim::renderRaycast(scene, cMo, cam, 320, 240, {}, r2);
  EXPECT_EQ(r1.image.at<std::uint8_t>(120, 160), r2.image.at<std::uint8_t>(120, 160));
}

TEST(RaycastThreads, OneAndTwoThreadsAreBitwiseIdentical) {
  const sim::RaycastScene scene(mixedScene());
  const CameraParameters cam{386, 386, 160, 120};
  for (const int k : {1, 2}) {
    const Pose cMo = pose(0.05, -0.02, 0.9, 0.2, -0.25, 0.1);
    sim::RaycastRendering one, two;
    sim::renderRaycast(scene, cMo, cam, 317, 239, {k, 9, 1}, one);
    sim::renderRaycast(scene, cMo, cam, 317, 239, {k, 9, 2}, two);
    EXPECT_TRUE(identical(one.image, two.image)) << "k = " << k;
    EXPECT_TRUE(identical(one.depth, two.depth)) << "k = " << k;
    EXPECT_TRUE(identical(one.object_id, two.object_id)) << "k = " << k;
    EXPECT_EQ(one.uncovered, two.uncovered);
    // Every surface of the scene is in view.
    for (const int id : {0, 1, 2, 3}) EXPECT_GT(cv::countNonZero(one.object_id == id), 100) << "id " << id;
  }
}

}  // namespace
}  // namespace histvs::test
