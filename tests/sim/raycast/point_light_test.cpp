// The ray caster under a point light (docs/lighting.md): Lambert and the
// Blinn-Phong highlight at pixels computed by hand, a shadow cast by a box
// (Embree occlusion rays) and by a disc, the planar renderer's image of the
// same lit plane, and the scene file's light and material keys.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "../light_support.hpp"
#include "histvs/error.hpp"
#include "histvs_sim/raycast/raycast_renderer.hpp"
#include "histvs_sim/raycast/scene_loader.hpp"
#include "histvs_sim/render/planar_renderer.hpp"
#include "histvs_sim/render/texture.hpp"
#include "raycast_test_support.hpp"

namespace histvs::test {
namespace {

const CameraParameters kCam{386, 386, 160, 120};
constexpr double kZ = 0.5;
constexpr double kAlbedo = 100;

// A plane of uniform albedo: an image texture of one grey level.
sim::SceneDescription uniformScene(const TempDir& dir) {
  const std::string path = dir.path("uniform.png");
  cv::imwrite(path, cv::Mat(48, 64, CV_8UC1, cv::Scalar(kAlbedo)));
  sim::TextureSpec t;
  t.kind = sim::TextureKind::image;
  t.path = path;
  sim::SceneDescription d;
  d.surfaces.push_back(plane(0.36, 0.258, t));
  return d;
}

cv::Mat render(const sim::SceneDescription& d, const sim::Illumination& il, int k = 1) {
  const sim::RaycastScene scene(d);
  sim::RaycastRendering out;
  sim::renderRaycast(scene, translation(0, 0, kZ), kCam, 320, 240, {k, 0, 2}, il, out);
  return out.image;
}

int at(const cv::Mat& m, int u, int v) { return m.at<std::uint8_t>(v, u); }

Eigen::Vector3d pointAt(double u, double v) { return kZ * pixelRay(kCam, u, v); }

TEST(PointLight, LambertAtAKnownPixel) {
  TempDir dir;
  // World (0.1, 0, -0.3): 0.3 m in front of the plane, camera (0.1, 0, 0.2).
  const cv::Mat img = render(uniformScene(dir), {test::worldLight({0.1, 0, -0.3}), std::nullopt, std::nullopt});
  for (const auto& [u, v] : {std::pair{200, 120}, std::pair{40, 200}}) {
    const Eigen::Vector3d to_light = Eigen::Vector3d(0.1, 0, 0.2) - pointAt(u, v);
    const double r2 = to_light.squaredNorm();
    const double expected = kAlbedo * (0.25 + 0.75 * (0.09 / r2) * (0.3 / std::sqrt(r2)));
    EXPECT_NEAR(at(img, u, v), expected, 0.5 + 1e-6) << u << "," << v;
  }
}

TEST(PointLight, BlinnPhongHighlightAtTheMirrorPixel) {
  TempDir dir;
  sim::SceneDescription d = uniformScene(dir);
  d.surfaces[0].material = {0.4, 4000};
  // The light at x = lx mirrors 48 px right of the centre (lighting_test.cpp).
  const double lx = 48 * kZ / (kCam.px * 0.625);
  const cv::Mat img = render(d, {test::worldLight({lx, 0, -0.3}), std::nullopt, std::nullopt});
  const Eigen::Vector3d to_light = Eigen::Vector3d(lx, 0, 0.2) - pointAt(208, 120);
  const double r2 = to_light.squaredNorm(), e = 0.09 / r2;
  EXPECT_NEAR(at(img, 208, 120), kAlbedo * (0.25 + 0.75 * e * 0.3 / std::sqrt(r2)) + 255 * 0.4 * e, 0.5 + 1e-6);
  EXPECT_GT(at(img, 208, 120), at(img, 203, 120) + 5);
  // The Illumination's material replaces the surface's.
  const cv::Mat matte = render(d, {test::worldLight({lx, 0, -0.3}), sim::Material{}, std::nullopt});
  EXPECT_NEAR(at(matte, 208, 120), kAlbedo * (0.25 + 0.75 * e * 0.3 / std::sqrt(r2)), 0.5 + 1e-6);
}

TEST(PointLight, ABoxCastsAShadowThroughOcclusionRays) {
  TempDir dir;
  sim::SceneDescription d = uniformScene(dir);
  // A 2 cm box halfway between the light and the plane point seen at
  // (121, 120); the camera sees the box elsewhere, near u = 188.
  const Eigen::Vector3d light(0.1, 0, -0.3), target = pointAt(121, 120) - Eigen::Vector3d(0, 0, kZ);
  sim::Surface box;
  box.kind = sim::SurfaceKind::box;
  box.width_m = box.height_m = box.depth_m = 0.02;
  box.world_from_surface = translation(0.5 * (light.x() + target.x()), 0.5 * (light.y() + target.y()),
                                       0.5 * (light.z() + target.z()));
  box.id = 1;
  d.surfaces.push_back(box);
  const sim::Illumination il{test::worldLight(light), std::nullopt, std::nullopt};
  const cv::Mat img = render(d, il);
  const sim::RaycastScene scene(d);
  sim::RaycastRendering out;
  sim::renderRaycast(scene, translation(0, 0, kZ), kCam, 320, 240, {1, 0, 2}, il, out);
  ASSERT_EQ(out.object_id.at<int>(120, 121), 0);  // the plane, in the box's shadow
  EXPECT_EQ(at(img, 121, 120), kAlbedo * 0.25);
  // Outside the shadow (and outside the box's image): the Lambert value.
  ASSERT_EQ(out.object_id.at<int>(120, 250), 0);
  const Eigen::Vector3d to_light = Eigen::Vector3d(0.1, 0, 0.2) - pointAt(250, 120);
  const double r2 = to_light.squaredNorm();
  EXPECT_NEAR(at(img, 250, 120), kAlbedo * (0.25 + 0.75 * (0.09 / r2) * (0.3 / std::sqrt(r2))), 0.5 + 1e-6);
  // A directional light casts none (the format's first light is unchanged).
  sim::SceneDescription directional = d;
  directional.light = sim::DirectionalLight{light - target, 0.25};
  EXPECT_GT(at(render(directional, {}), 121, 120), kAlbedo * 0.25 + 20);
}

TEST(PointLight, ADiscCastsAShadowToo) {
  TempDir dir;
  const Eigen::Vector3d light(0.1, 0, -0.3), target = pointAt(121, 120) - Eigen::Vector3d(0, 0, kZ);
  sim::ShadowDisc disc;
  disc.centre = 0.5 * (light + target);
  disc.normal = light - target;
  disc.radius_m = 0.01;
  const cv::Mat img = render(uniformScene(dir), {test::worldLight(light), std::nullopt, disc});
  EXPECT_EQ(at(img, 121, 120), kAlbedo * 0.25);
  EXPECT_GT(at(img, 250, 120), kAlbedo * 0.25 + 20);
}

TEST(PointLight, ThePlanarRendererDrawsTheSameLitPlane) {
  sim::SceneDescription d;
  d.surfaces.push_back(plane(0.36, 0.258));  // procedural texture, seed 1, 640 x 480
  const sim::PlanarScene planar{sim::proceduralTexture(640, 480, 1), 0.36, 0.258};
  const Pose cMo = pose(0.02, -0.01, 0.45, 0.1, -0.15, 0.2);
  sim::ShadowDisc disc;
  disc.centre = Eigen::Vector3d(0.05, 0.0, -0.12);
  disc.normal = Eigen::Vector3d(0.3, 0, -1);
  disc.radius_m = 0.02;
  sim::PointLight ring;
  ring.reference_distance_m = 0.45;
  for (const sim::Illumination& il : {sim::Illumination{ring, sim::Material{0.3, 30}, std::nullopt},
                                      sim::Illumination{test::worldLight({0.1, -0.05, -0.25}), sim::Material{0.2, 60}, disc}}) {
    for (int k : {1, 2}) {
      sim::Rendering ref;
      sim::renderPlanar(planar, cMo, kCam, 320, 240, {k, 17, 1}, il, ref);
      const sim::RaycastScene scene(d);
      sim::RaycastRendering out;
      sim::renderRaycast(scene, cMo, kCam, 320, 240, {k, 17, 2}, il, out);
      cv::Mat diff;
      cv::absdiff(ref.image, out.image, diff);
      EXPECT_LT(cv::mean(diff)[0], 0.5) << k;
      // Rounding may put a sample on the other side of a shadow's edge.
      EXPECT_LT(cv::countNonZero(diff > 1), 320 * 240 / 1000) << k;
      // And the light does something: against the unlit image.
      sim::Rendering unlit;
      sim::renderPlanar(planar, cMo, kCam, 320, 240, {k, 17, 1}, unlit);
      EXPECT_GT(cv::norm(unlit.image, ref.image, cv::NORM_L1) / (320 * 240), 2.0);
    }
  }
}

TEST(PointLight, SceneFilesDeclareThePointLightAndMaterials) {
  TempDir dir;
  const sim::SceneDescription d = sim::parseScene(R"(
light: {kind: point, attached: world, position: [0.1, 0, -0.3], intensity: 2, ambient: 0.2, reference_distance: 0.4}
surfaces:
  - kind: plane
    size: [0.36, 0.258]
    material: {ks: 0.3, shininess: 25}
)",
                                                  "s.yaml", dir.path(""));
  ASSERT_TRUE(d.point_light);
  EXPECT_FALSE(d.light);
  EXPECT_EQ(d.point_light->attached, sim::LightAttachment::world);
  EXPECT_DOUBLE_EQ(d.point_light->position.x(), 0.1);
  EXPECT_DOUBLE_EQ(d.point_light->intensity, 2);
  EXPECT_DOUBLE_EQ(d.point_light->reference_distance_m, 0.4);
  EXPECT_DOUBLE_EQ(d.surfaces[0].material.ks, 0.3);
  EXPECT_DOUBLE_EQ(d.surfaces[0].material.shininess, 25);
  // The scene's own point light shades as the Illumination's does.
  sim::SceneDescription plain = d;
  plain.point_light.reset();
  const cv::Mat own = render(d, {});
  const cv::Mat given = render(plain, {d.point_light, std::nullopt, std::nullopt});
  EXPECT_EQ(cv::norm(own, given, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(own, render(plain, {}), cv::NORM_L1), 0);
  // The ring light is the default point light.
  const sim::SceneDescription ring = sim::parseScene("light: {kind: point}\nsurfaces: []\n", "r.yaml", dir.path(""));
  ASSERT_TRUE(ring.point_light);
  EXPECT_EQ(ring.point_light->attached, sim::LightAttachment::camera);
}

std::string loadError(const std::string& text) {
  try {
    sim::parseScene(text, "bad.yaml", "");
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(PointLight, BadLightsAndMaterialsNameTheValue) {
  EXPECT_NE(loadError("light: {kind: spot}\nsurfaces: []\n").find("unknown light kind 'spot'"), std::string::npos)
      << loadError("light: {kind: spot}\nsurfaces: []\n");
  EXPECT_NE(loadError("light: {kind: point, attached: sky}\nsurfaces: []\n").find("unknown attachment 'sky'"),
            std::string::npos);
  EXPECT_NE(loadError("light: {kind: point, attached: world}\nsurfaces: []\n").find("'position' is missing"),
            std::string::npos);
  const std::string ks = loadError("surfaces:\n  - {kind: plane, size: [1, 1], material: {ks: 1.5}}\n");
  EXPECT_NE(ks.find("surfaces[0].material.ks: must be within 0..1, got 1.5"), std::string::npos) << ks;
  const std::string n = loadError("surfaces:\n  - {kind: plane, size: [1, 1], material: {shininess: -3}}\n");
  EXPECT_NE(n.find("surfaces[0].material.shininess: must be positive, got -3"), std::string::npos) << n;
  sim::SceneDescription both;
  both.light = sim::DirectionalLight{};
  both.point_light = sim::PointLight{};
  try {
    both.validate();
    ADD_FAILURE() << "two lights accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("got both"), std::string::npos);
  }
}

}  // namespace
}  // namespace histvs::test
