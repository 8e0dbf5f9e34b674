// Colour: both renderers draw R, G and B with the grey image their luma and
// leave the grey path bit for bit as it was; the colour histogram features
// (per channel, rg-chromaticity, hue-saturation) have kernel-form Jacobians
// that follow re-rendered colour images (docs/derivation.md
// [colour-histograms]); the chromaticity planes ignore a gain; the paper
// presets converge on the colour Klimt, judged by the true pose error; bad
// input gets a sentence.
#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/core.hpp>

#include "fidelity_support.hpp"
#include "histvs/colour_servo_feature.hpp"
#include "histvs/error.hpp"
#include "histvs/method.hpp"
#include "histvs_sim/raycast/raycast_renderer.hpp"
#include "histvs_sim/raycast/scene_loader.hpp"
#include "histvs_sim/scenarios/fidelity.hpp"
#include "histvs_sim/scenarios/scenario_run.hpp"

using namespace histvs;

namespace {

template <class F>
void expectMessage(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << needle << "'";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

std::uint64_t fnv1a(const cv::Mat& m) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (int v = 0; v < m.rows; ++v)
    for (int u = 0; u < m.cols * static_cast<int>(m.elemSize()); ++u) {
      h ^= m.ptr<std::uint8_t>(v)[u];
      h *= 0x100000001b3ull;
    }
  return h;
}

Pose oblique() {
  Vector6d p;
  p << 0.03, -0.02, 0.75, 0.1, -0.05, 0.2;
  return poseFromVector(p);
}

Pose frontal() {
  Vector6d p;
  p << 0, 0, 0.8, 0, 0, 0;
  return poseFromVector(p);
}

const char* kScene = R"(
surfaces:
  - kind: plane
    size: [1.44, 1.032]
    texture: {kind: procedural, seed: 7}
  - kind: box
    size: [0.2, 0.2, 0.15]
    pose: [0.1, 0, -0.075, 0, 0, 0.4]
    texture: {kind: procedural, seed: 2, mapping: triplanar, scale: 0.25}
light: {towards: [0.3, -0.5, -1], ambient: 0.3}
)";

// The paper-6dof view of the colour Klimt (or the procedural colour texture).
test::SimView colourView() {
  test::SimView v = test::simPaperView(test::Texture::klimt);
  v.scene.colour = sim::defaultColourTexture();
  sim::lumaOf(v.scene.colour, v.scene.texture);
  return v;
}

}  // namespace

TEST(Colour, TheGreyPathRendersTheSameBytesAsBeforeColourExisted) {
  // FNV-1a of the grey images rendered by the commit before colour
  // rendering (df8256b): procedural texture seed 7 on the paper-6dof plane,
  // and a lit ray-cast plane and box.
  const CameraParameters cam{386, 386, 160, 120};
  sim::PlanarScene plane{sim::proceduralTexture(640, 480, 7), 1.44, 1.032};
  const std::uint64_t planar[2][2] = {{0x835d20ea395ce67aull, 0xc0619c6952c57850ull},
                                      {0xe1e95ef2e9890124ull, 0x88158f76deae2389ull}};
  sim::Rendering r;
  for (int k = 1; k <= 2; ++k) {
    int i = 0;
    for (const Pose& p : {frontal(), oblique()}) {
      sim::renderPlanar(plane, p, cam, 320, 240, {k, 0}, r);
      EXPECT_EQ(fnv1a(r.image), planar[k - 1][i++]) << "planar, " << k << "x" << k;
      for (const cv::Mat& c : r.colour) EXPECT_TRUE(c.empty());
    }
  }
  const sim::RaycastScene scene(sim::parseScene(kScene, "colour_test", "."));
  sim::RaycastRendering rr;
  int i = 0;
  for (const Pose& p : {frontal(), oblique()}) {
    sim::renderRaycast(scene, p, cam, 320, 240, {1, 0, 1}, rr);
    EXPECT_EQ(fnv1a(rr.image), (i++ == 0 ? 0x832a6b225ac641ffull : 0x496ccaaa8cbd7cbfull)) << "raycast";
    for (const cv::Mat& c : rr.colour) EXPECT_TRUE(c.empty());
  }
}

TEST(Colour, BothRenderersDrawColourWithTheLumaAsTheGreyImage) {
  const CameraParameters cam{386, 386, 160, 120};
  sim::PlanarScene plane;
  plane.colour = sim::proceduralColourTexture(640, 480, 1);
  sim::lumaOf(plane.colour, plane.texture);
  sim::Rendering planar;
  sim::renderPlanar(plane, oblique(), cam, 320, 240, {}, planar);
  cv::Mat luma;
  sim::lumaOf(planar.colour, luma);
  EXPECT_EQ(cv::norm(luma, planar.image, cv::NORM_INF), 0);
  // The channels differ: this is colour, not grey thrice.
  EXPECT_GT(cv::norm(planar.colour[0], planar.colour[2], cv::NORM_L1) / (320.0 * 240.0), 3.0);

  // The same plane in the ray caster (procedural seed 1, 640 x 480) matches
  // the planar renderer plane for plane, to rounding.
  sim::SceneDescription d;
  sim::Surface s;
  s.kind = sim::SurfaceKind::plane;
  s.width_m = 0.36;
  s.height_m = 0.258;
  d.surfaces.push_back(s);
  const sim::RaycastScene scene(d);
  sim::RaycastOptions o;
  o.colour = true;
  o.threads = 1;
  sim::RaycastRendering rr;
  sim::renderRaycast(scene, oblique(), cam, 320, 240, o, rr);
  for (std::size_t c = 0; c < 3; ++c) {
    cv::Mat diff;
    cv::absdiff(rr.colour[c], planar.colour[c], diff);
    EXPECT_LT(cv::mean(diff)[0], 0.5) << "plane " << c;
  }
  EXPECT_EQ(rr.uncovered, planar.uncovered);
}

TEST(Colour, TheColourKlimtIsTheColourOfTheGreyOne) {
  if (sim::defaultColourTexturePath().empty()) GTEST_SKIP() << "visp-images-data is not installed";
  const sim::ColourPlanes c = sim::loadColourTexture(sim::defaultColourTexturePath());
  const cv::Mat grey = sim::loadTexture(sim::defaultTexturePath());
  ASSERT_EQ(c[0].size(), grey.size());
  cv::Mat luma, diff;
  sim::lumaOf(c, luma);
  cv::absdiff(luma, grey, diff);
  EXPECT_LT(cv::mean(diff)[0], 2.0);
}

namespace {

sim::FidelityReport colourFidelity(ColourSpace space, const Pose& at) {
  const test::SimView view = colourView();
  const sim::FidelityCase c = test::fidelityCase(view, at);
  ColourServoOptions o;
  o.space = space;
  o.bins = 16;
  ColourServoFeature f(o, view.camera, 320, 240);
  ColourServoFeature::Histograms hs;
  const sim::FidelityReport r = sim::measureFrameHistogramFidelity(
      c,
      [&](const Frame& frame, const PreparedDepthView& depth, Eigen::MatrixXd& h, RowsX6& dh) {
        f.compute(frame, depth, hs);
        h = hs.h;
        dh = hs.dh;
      },
      o.sqrt_epsilon);
  test::printFidelity("colour " + toString(space), r);
  return r;
}

Pose offPose() {
  Vector6d r;
  r << 0.003, -0.002, 0.004, 0.3 * M_PI / 180, -0.2 * M_PI / 180, 0.4 * M_PI / 180;
  return poseFromVector(r);
}

}  // namespace

TEST(Colour, KernelFormJacobiansFollowReRenderedColourImages) {
  for (ColourSpace space : {ColourSpace::rgb, ColourSpace::rg_chromaticity, ColourSpace::hue_saturation})
    for (const Pose& at : {Pose::Identity(), offPose()}) {
      const sim::FidelityReport r = colourFidelity(space, at);
      EXPECT_GE(r.overall_bins.cosine, 0.95) << toString(space);
      EXPECT_NEAR(r.overall_bins.norm_ratio, 1.0, 0.15) << toString(space);
    }
}

TEST(Colour, ChromaticityPlanesIgnoreAGainAndHueIgnoresAnOffset) {
  const test::SimView view = colourView();
  sim::Rendering r;
  sim::renderPlanar(view.scene, view.cMo(), view.camera, 320, 240, {}, r);
  // Channels squeezed into 20..122, then doubled: exact in 8 bits.
  std::array<cv::Mat, 3> half, doubled, shifted;
  for (std::size_t c = 0; c < 3; ++c) {
    r.colour[c].convertTo(half[c], CV_8UC1, 0.4, 20);
    half[c].convertTo(doubled[c], CV_8UC1, 2, 0);
    half[c].convertTo(shifted[c], CV_8UC1, 1, 60);
  }
  auto histograms = [&](ColourSpace space, const std::array<cv::Mat, 3>& planes) {
    ColourServoOptions o;
    o.space = space;
    ColourServoFeature f(o, view.camera, 320, 240);
    Frame frame{greyView(planes[0]), {}, 0.8};
    for (std::size_t c = 0; c < 3; ++c) frame.colour[c] = greyView(planes[c]);
    ColourServoFeature::Histograms h;
    f.compute(frame, {}, h);
    return h.h;
  };
  // Rounding of r = R / (R + G + B) to 8 bits moves few pixels by one level.
  for (ColourSpace space : {ColourSpace::rg_chromaticity, ColourSpace::hue_saturation}) {
    const Eigen::MatrixXd a = histograms(space, half), b = histograms(space, doubled);
    EXPECT_LT((a - b).cwiseAbs().maxCoeff(), 0.02) << toString(space);
  }
  const Eigen::MatrixXd rgb_a = histograms(ColourSpace::rgb, half), rgb_b = histograms(ColourSpace::rgb, doubled);
  EXPECT_GT((rgb_a - rgb_b).cwiseAbs().maxCoeff(), 0.1);
  // The hue plane (the first of each window's pair of planes) under an offset.
  const Eigen::MatrixXd hs_a = histograms(ColourSpace::hue_saturation, half),
                        hs_c = histograms(ColourSpace::hue_saturation, shifted);
  const Eigen::Index windows = hs_a.rows() / 2;
  EXPECT_LT((hs_a.topRows(windows) - hs_c.topRows(windows)).cwiseAbs().maxCoeff(), 0.02);
  EXPECT_GT((hs_a.bottomRows(windows) - hs_c.bottomRows(windows)).cwiseAbs().maxCoeff(), 0.05);
}

namespace {

void expectConvergesInColour(const std::string& scenario, const std::string& method_name) {
  sim::Scenario s = sim::scenario(scenario);
  s.scene.colour = true;
  if (!method_name.empty()) s.method = method(method_name);
  const sim::ScenarioRun run = sim::runScenario(s);
  const ServoSummary& r = run.summary;
  std::printf("  %s in colour, %s: %s\n", scenario.c_str(), s.method.name.c_str(), r.briefReport().c_str());
  ASSERT_TRUE(r.pose_known);
  EXPECT_GT(r.initial_error.translation_m, 0.02);
  EXPECT_LT(r.final_error.translation_m, 1e-3) << scenario << " " << s.method.name;
  EXPECT_LT(r.final_error.rotation_deg, 0.1) << scenario << " " << s.method.name;
  EXPECT_TRUE(r.success);
}

}  // namespace

TEST(Colour, ThePaperPresetsConvergeOnTheColourTexture) {
  for (const char* scenario : {"paper-4dof", "paper-6dof"}) {
    expectConvergesInColour(scenario, "");
    expectConvergesInColour(scenario, "colour-photometric");
    expectConvergesInColour(scenario, "chromaticity-zncc");
  }
}

TEST(Colour, BadInputGetsASentence) {
  const CameraParameters cam{386, 386, 160, 120};
  ColourServoFeature f({}, cam, 320, 240);
  const cv::Mat grey(240, 320, CV_8UC1, cv::Scalar(100));
  expectMessage([&] { f.setDesired(Frame{greyView(grey), {}, 0.8}); }, "the frame is grey");
  expectMessage([&] { (void)f.evaluate(Frame{greyView(grey), {}, 0.8}); }, "setDesired");
  const cv::Mat small(200, 320, CV_8UC1, cv::Scalar(100));
  Frame mixed{greyView(grey), {}, 0.8};
  mixed.colour = {greyView(grey), greyView(small), greyView(grey)};
  expectMessage([&] { f.setDesired(mixed); }, "320 x 200");
  expectMessage([&] { (void)f.plane(2); }, "planes 0..1");
  ColourServoOptions o;
  o.bins = 1;
  expectMessage([&] { ColourServoFeature(o, cam, 320, 240); }, "got 1");
  expectMessage([] { (void)parse<ColourSpace>("lab"); }, "rg-chromaticity");
  Stage st{StageKind::colour};
  st.preprocessing.blur_sigma = 2;
  expectMessage([&] { st.validate(); }, "blur_sigma 2");
  expectMessage([] { (void)sim::loadColourTexture("/nonexistent/klimt.ppm"); }, "/nonexistent/klimt.ppm");
  sim::PlanarScene scene{sim::proceduralTexture(64, 48, 1), 1, 1};
  scene.colour = sim::proceduralColourTexture(64, 40, 1);
  expectMessage([&] { scene.validate(); }, "64 x 40");
  // A colour method on a grey scene says what is missing.
  sim::Scenario s = sim::scenario("paper-4dof");
  s.method = method("chromaticity-zncc");
  expectMessage([&] { (void)sim::runScenario(s); }, "Frame::colour");
}
