// Heightfield reliefs and OBJ meshes: the two kinds Embree sees as plain
// triangles.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <opencv2/core.hpp>

#include "histvs/error.hpp"
#include "histvs_sim/raycast/raycast_renderer.hpp"
#include "histvs_sim/raycast/scene_loader.hpp"
#include "histvs_sim/raycast/scene_presets.hpp"
#include "raycast_test_support.hpp"

namespace histvs::test {
namespace {

TEST(RaycastRelief, HitPointsLieOnTheSinusoidalSurface) {
  const double a = 0.01, f = 5.0, k = 2 * std::numbers::pi * f;
  sim::ReliefOptions o;
  o.texture = {};
  const sim::RaycastScene scene(sim::relief(a, f, o));
  const CameraParameters cam{386, 386, 160, 120};
  const Pose cMo = pose(0.02, -0.03, 0.8, 0.25, -0.15, 0.1);
  sim::RaycastRendering out;
  sim::renderRaycast(scene, cMo, cam, 320, 240, {}, out);
  ASSERT_EQ(out.uncovered, 0);

  const Pose wMc = cMo.inverse();
  double worst = 0, lowest = 0, highest = 0;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      const Eigen::Vector3d p = wMc * (double(out.depth.at<float>(v, u)) * pixelRay(cam, u, v));
      worst = std::max(worst, std::abs(p.z() - a * std::sin(k * p.x()) * std::sin(k * p.y())));
      lowest = std::min(lowest, p.z());
      highest = std::max(highest, p.z());
    }
  // 32 cells per wavelength: the facets stay within a few thousandths of
  // the amplitude of the smooth surface (plus the float depth's rounding).
  EXPECT_LT(worst, 0.02 * a);
  EXPECT_LT(lowest, -0.9 * a);
  EXPECT_GT(highest, 0.9 * a);
}

TEST(RaycastRelief, ZeroAmplitudeIsThePlane) {
  sim::ReliefOptions o;
  o.texture = {};
  const sim::RaycastScene relief(sim::relief(0.0, 3.0, o));
  sim::SceneDescription d;
  d.surfaces.push_back(plane(o.width_m, o.height_m));
  const sim::RaycastScene flat(d);
  const CameraParameters cam{386, 386, 160, 120};
  const Pose cMo = pose(0, 0, 0.9, 0.2, 0.1, 0);
  sim::RaycastRendering r, p;
  sim::renderRaycast(relief, cMo, cam, 320, 240, {}, r);
  sim::renderRaycast(flat, cMo, cam, 320, 240, {}, p);
  cv::Mat diff;
  cv::absdiff(r.image, p.image, diff);
  EXPECT_LT(cv::mean(diff)[0], 0.5);
  EXPECT_LT(cv::norm(r.depth, p.depth, cv::NORM_INF), 1e-6);
}

// A square in millimetres whose texture coordinates spread the image over
// it the way a plane's uv mapping does.
constexpr const char* kSquareObj =
    "v -180 -129 0\nv 180 -129 0\nv 180 129 0\nv -180 129 0\n"
    "vt 0 1\nvt 1 1\nvt 1 0\nvt 0 0\n"
    "f 1/1 2/2 3/3 4/4\n";

TEST(RaycastMesh, TexturedObjSquareRendersLikeThePlane) {
  const TempDir dir;
  dir.write("square.obj", kSquareObj);
  const std::string yaml = dir.write("scene.yaml",
                                     "surfaces:\n"
                                     "  - kind: mesh\n"
                                     "    path: square.obj\n"
                                     "    scale: 0.001\n"
                                     "    texture: {kind: procedural, seed: 1}\n");
  const sim::RaycastScene mesh(sim::loadSceneFile(yaml));
  EXPECT_EQ(mesh.triangleCount(), 2u);
  sim::SceneDescription d;
  d.surfaces.push_back(plane(0.36, 0.258));
  const sim::RaycastScene flat(d);

  const CameraParameters cam{386, 386, 160, 120};
  const Pose cMo = pose(0.03, 0.01, 0.45, -0.3, 0.35, 0.2);
  sim::RaycastRendering m, p;
  sim::renderRaycast(mesh, cMo, cam, 320, 240, {}, m);
  sim::renderRaycast(flat, cMo, cam, 320, 240, {}, p);
  cv::Mat diff;
  cv::absdiff(m.image, p.image, diff);
  EXPECT_LT(cv::mean(diff)[0], 0.5);
  long both = 0, mismatched = 0;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      const float zm = m.depth.at<float>(v, u), zp = p.depth.at<float>(v, u);
      if ((zm > 0) != (zp > 0)) ++mismatched;
      if (zm > 0 && zp > 0) {
        ++both;
        EXPECT_NEAR(zm, zp, 1e-6 * zp);
      }
    }
  EXPECT_GT(both, 10000);
  EXPECT_LE(mismatched, 3);  // a mesh's outline is Embree's single-precision one
}

TEST(RaycastMesh, UvMappingNeedsTextureCoordinates) {
  const TempDir dir;
  dir.write("bare.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const std::string yaml = dir.write("scene.yaml", "surfaces:\n  - {kind: mesh, path: bare.obj}\n");
  const sim::SceneDescription d = sim::loadSceneFile(yaml);
  try {
    const sim::RaycastScene scene(d);
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("bare.obj"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("vt"), std::string::npos) << e.what();
  }
  sim::SceneDescription triplanar = d;
  triplanar.surfaces[0].texture.mapping = sim::TextureMapping::triplanar;
  EXPECT_NO_THROW(sim::RaycastScene{triplanar});
}

}  // namespace
}  // namespace histvs::test
