// Light that the renderers compute (docs/lighting.md): each shading term of
// the planar renderer against a pixel computed by hand, the shadow of a
// disc, motion blur in the plant, the new conditions and what they refuse.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>

#include "histvs/error.hpp"
#include "histvs_sim/plant/conditions.hpp"
#include "histvs_sim/plant/simulated_plant.hpp"
#include "histvs_sim/render/planar_renderer.hpp"
#include "histvs_sim/render/shading.hpp"
#include "histvs_sim/render/texture.hpp"
#include "histvs_sim/scenarios/scenario_run.hpp"
#include "light_support.hpp"

namespace {

using namespace histvs;

const CameraParameters kCam{386, 386, 160, 120};
constexpr double kAlbedo = 100;
constexpr double kZ = 0.5;

Pose translation(double x, double y, double z) {
  Vector6d r;
  r << x, y, z, 0, 0, 0;
  return poseFromVector(r);
}

// A uniform plane, so that every sample's albedo is kAlbedo exactly.
// 1 x 0.8 m: it fills the view from kZ.
sim::PlanarScene uniformPlane() { return {cv::Mat(480, 640, CV_8UC1, cv::Scalar(kAlbedo)), 1.0, 0.8}; }

// The camera-frame point of pixel (u, v) on the plane z = kZ.
Eigen::Vector3d pointAt(double u, double v) { return kZ * Eigen::Vector3d((u - kCam.u0) / kCam.px, (v - kCam.v0) / kCam.py, 1); }

cv::Mat render(const sim::Illumination& il, const sim::PlanarScene& scene = uniformPlane(), int k = 1) {
  sim::Rendering r;
  sim::renderPlanar(scene, translation(0, 0, kZ), kCam, 320, 240, {k, 0, 1}, il, r);
  return r.image;
}

int at(const cv::Mat& m, int u, int v) { return m.at<std::uint8_t>(v, u); }

std::string message(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(Lighting, LambertAtAPixelOfAPlaneUnderAPointLight) {
  // World (0.1, 0, -0.3) is camera (0.1, 0, 0.2): 0.3 m in front of the plane.
  const sim::Illumination il{test::worldLight({0.1, 0, -0.3}), std::nullopt, std::nullopt};
  const cv::Mat img = render(il);
  for (const auto& [u, v] : {std::pair{200, 120}, std::pair{60, 30}, std::pair{300, 200}}) {
    const Eigen::Vector3d p = pointAt(u, v), to_light = Eigen::Vector3d(0.1, 0, 0.2) - p;
    const double r2 = to_light.squaredNorm();
    const double cos_l = 0.3 / std::sqrt(r2);  // the normal towards the camera is -z
    const double e = 0.09 / r2;                // intensity 1 at 0.3 m
    const double expected = kAlbedo * (0.25 + 0.75 * e * cos_l);
    EXPECT_NEAR(at(img, u, v), expected, 0.5 + 1e-9) << u << "," << v;
  }
  // Without the light the plane is its albedo.
  EXPECT_EQ(at(render({}), 200, 120), kAlbedo);
}

TEST(Lighting, BlinnPhongPeaksAtTheMirrorPixel) {
  // The camera's mirror image is (0, 0, 2 Z); the light's reflection reaches
  // the camera through the plane point on the line from the light to it.
  // A light at x = lx, 0.3 m in front of the plane, mirrors at (5/8) lx:
  // 48 px right of the centre for lx = 48 Z / (px 5/8).
  const double lx = 48 * kZ / (kCam.px * 0.625);
  sim::Illumination il{test::worldLight({lx, 0, -0.3}), sim::Material{0.4, 4000}, std::nullopt};
  const cv::Mat img = render(il);
  const Eigen::Vector3d light(lx, 0, 0.2), p = pointAt(208, 120), to_light = light - p;
  const double r2 = to_light.squaredNorm(), cos_l = 0.3 / std::sqrt(r2), e = 0.09 / r2;
  // n.h = 1 at the mirror pixel: the lobe's full 255 ks E.
  const double expected = kAlbedo * (0.25 + 0.75 * e * cos_l) + 255 * 0.4 * e;
  EXPECT_NEAR(at(img, 208, 120), expected, 0.5 + 1e-9);
  EXPECT_GT(at(img, 208, 120), at(img, 203, 120) + 5);
  EXPECT_GT(at(img, 208, 120), at(img, 213, 120) + 5);
  EXPECT_GT(at(img, 208, 120), at(img, 208, 115) + 5);
  // A Lambertian plane has no highlight there.
  il.material.reset();
  EXPECT_NEAR(at(render(il), 208, 120), kAlbedo * (0.25 + 0.75 * e * cos_l), 0.5 + 1e-9);
}

TEST(Lighting, ARingLightKeepsTheDesiredCentreAndDarkensTheCorners) {
  sim::PointLight ring;  // at the camera centre, reference distance = the plane's distance
  ring.reference_distance_m = kZ;
  const cv::Mat img = render({ring, std::nullopt, std::nullopt});
  EXPECT_EQ(at(img, 160, 120), kAlbedo);  // E = 1 and cos = 1 at the foot of the optical axis
  const Eigen::Vector3d p = pointAt(0, 0);
  const double c = kZ / p.norm();  // cos of the incidence; r = Z / c
  EXPECT_NEAR(at(img, 0, 0), kAlbedo * (0.3 + 0.7 * c * c * c), 0.5 + 1e-9);
  EXPECT_LT(at(img, 0, 0), 90);
}

TEST(Lighting, ADiscCastsItsShadowInsideAndNotOutside) {
  // The disc halfway between the light and the plane point seen at (120, 120).
  const Eigen::Vector3d light_w(0.1, 0, -0.3), target_c = pointAt(120, 120);
  const Eigen::Vector3d target_w = target_c - Eigen::Vector3d(0, 0, kZ);
  sim::ShadowDisc d;
  d.centre = 0.5 * (light_w + target_w);
  d.normal = light_w - target_w;
  d.radius_m = 0.01;
  const sim::Illumination lit{test::worldLight(light_w), std::nullopt, std::nullopt};
  const sim::Illumination shadowed{test::worldLight(light_w), std::nullopt, d};
  const cv::Mat a = render(lit), b = render(shadowed);
  EXPECT_EQ(at(b, 120, 120), kAlbedo * 0.25);  // ambient only
  EXPECT_GT(at(a, 120, 120), kAlbedo * 0.25 + 20);
  // The shadow's radius on the plane is about 2 x 1 cm: 30 px away is lit.
  EXPECT_EQ(at(b, 120, 150), at(a, 120, 150));
  EXPECT_EQ(at(b, 200, 120), at(a, 200, 120));
  EXPECT_TRUE(sim::discBlocks(d.centre, d.normal.normalized(), d.radius_m, target_w, light_w));
  EXPECT_FALSE(sim::discBlocks(d.centre, d.normal.normalized(), d.radius_m, target_w + Eigen::Vector3d(0.05, 0, 0),
                               light_w));
}

TEST(Lighting, NoIlluminationIsTheUnlitImageAndSupersamplingShadesEverySample) {
  const sim::PlanarScene scene{sim::proceduralTexture(640, 480, 3), 0.36, 0.258};
  for (int k : {1, 3}) {
    sim::Rendering plain;
    sim::renderPlanar(scene, translation(0.01, -0.02, kZ), kCam, 320, 240, {k, 0, 1}, plain);
    sim::Rendering empty;
    sim::renderPlanar(scene, translation(0.01, -0.02, kZ), kCam, 320, 240, {k, 0, 1}, sim::Illumination{}, empty);
    EXPECT_EQ(cv::norm(plain.image, empty.image, cv::NORM_INF), 0) << k;
  }
  // Every supersample is shaded: on the uniform plane, whose shading is
  // smooth, 3 x 3 samples give the image of one to a grey level.
  sim::PointLight ring;
  ring.reference_distance_m = kZ;
  const cv::Mat one = render({ring, std::nullopt, std::nullopt}, uniformPlane(), 1);
  const cv::Mat three = render({ring, std::nullopt, std::nullopt}, uniformPlane(), 3);
  EXPECT_LE(cv::norm(one, three, cv::NORM_INF), 1);
  EXPECT_LT(at(three, 0, 0), 90);
}

std::unique_ptr<sim::SceneRenderer> planar() {
  return std::make_unique<sim::PlanarRenderer>(sim::PlanarScene{sim::proceduralTexture(640, 480, 1), 0.36, 0.258});
}

sim::SimulatedPlant plant(const sim::Perturbations& p) {
  sim::SimulatedPlant s(planar(), kCam, 320, 240, translation(0, 0, 0.2), translation(0.01, 0, 0), 0.2);
  s.setPerturbations(p);
  return s;
}

TEST(Lighting, BlurAveragesTheSubFramesAlongTheLastMotion) {
  sim::Perturbations p;
  p.blur.exposure_s = 0.02;
  p.blur.subframes = 4;
  sim::SimulatedPlant s = plant(p);
  Vector6d v;
  v << 0.5, -0.2, 0.1, 0.3, -0.4, 1.0;  // m/s, rad/s
  const double dt = 0.04;
  const Pose wMc0 = s.cMo().inverse();
  s.actuate(v, dt);
  const cv::Mat blurred = cv::Mat(240, 320, CV_8UC1, const_cast<std::uint8_t*>(s.observe().image.data)).clone();
  // By hand: the camera moved by exp(v dt); the shutter was open the last
  // 0.02 s of it, sub-frame j at t = dt - 0.02 (1 - (j + 1/2) / 4).
  auto renderer = planar();
  cv::Mat sum = cv::Mat::zeros(240, 320, CV_32SC1);
  for (int j = 0; j < 4; ++j) {
    const double t = dt - 0.02 * (1 - (j + 0.5) / 4);
    sim::Rendering r;
    renderer->render((wMc0 * expSE3(v * t)).inverse(), kCam, 320, 240, r);
    cv::add(sum, r.image, sum, cv::noArray(), CV_32S);
  }
  cv::Mat expected(240, 320, CV_8UC1);
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) expected.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>((sum.at<int>(y, x) + 2) / 4);
  // exp(v dt) then exp(-v tau) against exp(v t): the same pose to rounding,
  // which may move a sample across a grey level's boundary.
  cv::Mat diff;
  cv::absdiff(blurred, expected, diff);
  EXPECT_LE(cv::norm(diff, cv::NORM_INF), 1);
  EXPECT_LT(cv::countNonZero(diff), 320 * 240 / 100);
  // And it is blurred: the sharp image at the final pose differs.
  sim::Rendering sharp;
  renderer->render(s.cMo(), kCam, 320, 240, sharp);
  EXPECT_GT(cv::norm(sharp.image, blurred, cv::NORM_L1) / (320 * 240), 1.0);
}

TEST(Lighting, BlurAtZeroVelocityIsTheSharpImage) {
  sim::Perturbations p;
  p.blur.exposure_s = 0.02;
  sim::SimulatedPlant s = plant(p);
  sim::SimulatedPlant sharp = plant({});
  s.actuate(Vector6d::Zero(), 0.04);
  sharp.actuate(Vector6d::Zero(), 0.04);
  const Frame a = s.observe(), b = sharp.observe();
  const cv::Mat ma(240, 320, CV_8UC1, const_cast<std::uint8_t*>(a.image.data));
  const cv::Mat mb(240, 320, CV_8UC1, const_cast<std::uint8_t*>(b.image.data));
  EXPECT_EQ(cv::norm(ma, mb, cv::NORM_INF), 0);
}

// The scenario's own plant, at its desired pose, lit as the condition says.
sim::SimulatedPlant scenarioPlant(const sim::Scenario& sc, const sim::Perturbations& p) {
  std::string label;
  const Pose cdMo = translation(0, 0, sc.scene.distance_m);
  sim::SimulatedPlant s(sim::makeRenderer(sc.scene, label), sc.scene.camera, sc.scene.width, sc.scene.height, cdMo,
                        Pose::Identity(), sc.scene.constant_z);
  s.setPerturbations(p);
  return s;
}

cv::Mat imageOf(const Frame& f) {
  return cv::Mat(f.image.height, f.image.width, CV_8UC1, const_cast<std::uint8_t*>(f.image.data)).clone();
}

TEST(Lighting, TheRingLightConditionLightsTheDesiredImageToo) {
  sim::Scenario sc = sim::scenario("paper-6dof");
  sim::applyCondition(sc, "ring-light");
  sim::SimulatedPlant lit = scenarioPlant(sc, sc.perturb), unlit = scenarioPlant(sc, {});
  const cv::Mat a = imageOf(lit.observe()), b = imageOf(unlit.observe());
  // The reference distance is the desired distance: the centre keeps its
  // brightness, the view's edges darken.
  EXPECT_LE(std::abs(at(a, 160, 120) - at(b, 160, 120)), 1);
  EXPECT_LT(cv::mean(a)[0], cv::mean(b)[0]);
  EXPECT_GT(cv::mean(a)[0], 0.8 * cv::mean(b)[0]);
}

TEST(Lighting, TheShadowConditionFallsFromIterationTen) {
  sim::Scenario sc = sim::scenario("paper-6dof");
  sim::applyCondition(sc, "shadow");
  sim::SimulatedPlant s = scenarioPlant(sc, sc.perturb);
  cv::Mat ninth, tenth;
  for (int i = 0; i <= 10; ++i) {
    const cv::Mat m = imageOf(s.observe());
    if (i == 9) ninth = m;
    if (i == 10) tenth = m;
  }
  const int shadowed = cv::countNonZero(ninth > tenth);
  EXPECT_GT(shadowed, 320 * 240 / 50);  // a shadow over part of the view
  EXPECT_LT(shadowed, 320 * 240 / 5);
  EXPECT_EQ(cv::countNonZero(ninth < tenth), 0);  // a shadow only darkens
}

TEST(Lighting, ConditionsCombineOnDifferentPartsAndRefuseTwoLights) {
  sim::Scenario s;
  sim::applyCondition(s, "occlusion+ring-light");
  EXPECT_GT(s.perturb.occluder.area_fraction, 0);
  ASSERT_TRUE(s.perturb.illumination.light);
  EXPECT_EQ(s.perturb.illumination.light->attached, sim::LightAttachment::camera);
  EXPECT_FALSE(s.perturb.illumination.material);
  sim::applyCondition(s, "noise+specular");
  EXPECT_EQ(s.perturb.occluder.area_fraction, 0);
  EXPECT_EQ(s.perturb.noise.sigma, 4);
  ASSERT_TRUE(s.perturb.illumination.material);
  EXPECT_GT(s.perturb.illumination.material->ks, 0);
  sim::applyCondition(s, "lighting+blur");
  EXPECT_FALSE(s.perturb.illumination.any());
  EXPECT_EQ(s.perturb.lighting.ramp, 40);
  EXPECT_DOUBLE_EQ(s.perturb.blur.exposure_s, 0.5 * s.loop.dt);
  const std::string clash = message([&] { sim::applyCondition(s, "ring-light+specular"); });
  EXPECT_NE(clash.find("ring-light and specular, which both set the light"), std::string::npos) << clash;
  EXPECT_NE(message([&] { sim::applyCondition(s, "shadow+ring-light"); }).find("both set the light"), std::string::npos);
  // The existing conditions set nothing new.
  for (const char* c : {"occlusion", "exposure", "lighting", "noise"}) {
    sim::applyCondition(s, c);
    EXPECT_FALSE(s.perturb.illumination.any()) << c;
    EXPECT_FALSE(s.perturb.blur.active()) << c;
  }
}

TEST(Lighting, BadInputNamesTheValue) {
  EXPECT_NE(message([] { sim::Material{0.2, -2}.validate(); }).find("shininess must be in (0, 10000], got -2"),
            std::string::npos);
  EXPECT_NE(message([] { sim::Material{1.5, 10}.validate(); }).find("ks must be in [0, 1], got 1.5"), std::string::npos);
  EXPECT_NE(message([] {
              sim::MotionBlur b;
              b.exposure_s = -0.1;
              b.validate();
            }).find("exposure time must be in [0, 10] s, got -0.1"),
            std::string::npos);
  EXPECT_NE(message([] { sim::parseLightAttachment("sky"); }).find("'sky'"), std::string::npos);
  sim::PointLight l;
  l.ambient = 1.5;
  EXPECT_NE(message([&] { l.validate(); }).find("ambient term must be in [0, 1], got 1.5"), std::string::npos);
  EXPECT_NE(message([] { sim::Illumination{std::nullopt, sim::Material{0.1, 5}, std::nullopt}.validate(); })
                .find("without a point light"),
            std::string::npos);
  sim::Perturbations p;
  p.illumination.light = sim::PointLight{};
  p.illumination.material = sim::Material{0.5, 0};
  EXPECT_NE(message([&] { plant(p); }).find("got 0"), std::string::npos);
}

}  // namespace
