// Depth modes: the selector's contract, and on non-planar ray-cast scenes
// the interaction matrices of each mode against finite differences of
// re-rendered images. The exact depth must follow the images better than
// the paper's constant Z does; the figures are printed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <vector>

#include "histvs/depth_mode.hpp"
#include "histvs/error.hpp"
#include "histvs/histogram_grid.hpp"
#include "histvs/photometric.hpp"
#include "histvs_sim/raycast/raycast_renderer.hpp"
#include "histvs_sim/raycast/scene_presets.hpp"
#include "histvs_sim/scenarios/fidelity.hpp"

using namespace histvs;

namespace {

constexpr double kDistance = 0.8;

sim::FidelityCase nonPlanarCase(const sim::SceneDescription& d, DepthMode mode, const Pose& at) {
  sim::FidelityCase c;
  c.renderer = std::make_shared<sim::RaycastRenderer>(std::make_shared<const sim::RaycastScene>(d));
  c.camera = {386.0, 386.0, 160.0, 120.0};
  c.distance_m = kDistance;
  c.cdMc = at;
  c.depth = mode;
  return c;
}

// A box 0.24 m high (0.3 of the distance) on the plane, off the axis.
sim::SceneDescription boxScene() {
  sim::PlaneWithObjectOptions o;
  o.object_size_m = 0.24;
  o.object_position_m = {0.05, -0.03};
  return sim::planeWithObject(o);
}

// A relief of 0.16 m amplitude (0.2 of the distance), one period in view.
sim::SceneDescription reliefScene() { return sim::relief(0.2 * kDistance, 1.25); }

struct Translation {
  double cosine = 0;       // mean over tx, ty, tz
  double ratio_error = 0;  // mean |norm ratio - 1| over tx, ty, tz
};
Translation translation(const std::array<sim::AxisFidelity, 6>& axes) {
  Translation t;
  for (int j = 0; j < 3; ++j) {
    t.cosine += axes[j].cosine / 3;
    t.ratio_error += std::abs(axes[j].norm_ratio - 1) / 3;
  }
  return t;
}

Pose offGoal() {
  Vector6d r;
  r << 0.004, -0.003, 0.005, 0.3 * M_PI / 180, -0.2 * M_PI / 180, 0.4 * M_PI / 180;
  return poseFromVector(r);
}

}  // namespace

TEST(DepthMode, NamesRoundTripAndBadNamesAreRefused) {
  for (DepthMode m : {DepthMode::constant, DepthMode::exact, DepthMode::desired})
    EXPECT_EQ(parse<DepthMode>(toString(m)), m);
  try {
    parse<DepthMode>("map");
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("'map'"), std::string::npos) << e.what();
  }
}

TEST(DepthMode, SelectorKeepsItsOwnCopyOfTheDesiredDepthAndRefusesMissingMaps) {
  std::vector<float> depth(12 * 10, 0.5f);
  std::vector<std::uint8_t> image(12 * 10, 100);
  const Frame with{GreyView(image.data(), 12, 10), DepthView(depth.data(), 12, 10), 0.8};
  const Frame without{GreyView(image.data(), 12, 10), {}, 0.8};

  DepthSelector desired(DepthMode::desired);
  desired.setDesired(with);
  depth.assign(depth.size(), 2.0f);  // the caller's buffer changes afterwards
  EXPECT_FLOAT_EQ(desired.select(without).view()(3, 4), 0.5f);

  DepthSelector exact(DepthMode::exact);
  exact.setDesired(with);
  EXPECT_FLOAT_EQ(exact.select(with).view()(3, 4), 2.0f);
  EXPECT_THROW(exact.select(without), InvalidArgument);
  EXPECT_THROW(DepthSelector(DepthMode::desired).setDesired(without), InvalidArgument);

  DepthSelector constant(DepthMode::constant);
  constant.setDesired(without);
  EXPECT_TRUE(constant.select(with).empty());
}

TEST(DepthMode, BadDepthIsRefusedWithThePixelAndTheValue) {
  std::vector<std::uint8_t> image(12 * 10, 100);
  for (float bad : {std::nanf(""), -0.25f}) {
    std::vector<float> depth(12 * 10, 0.5f);
    depth[4 * 12 + 7] = bad;
    const Frame f{GreyView(image.data(), 12, 10), DepthView(depth.data(), 12, 10), 0.8};
    for (DepthMode m : {DepthMode::exact, DepthMode::desired}) {
      DepthSelector selector(m);
      try {
        selector.setDesired(f);
        if (m == DepthMode::exact) selector.select(f);
        FAIL() << "no exception for " << bad;
      } catch (const InvalidArgument& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("(7, 4)"), std::string::npos) << what;
        EXPECT_NE(what.find(std::isnan(bad) ? "nan" : "-0.25"), std::string::npos) << what;
      }
    }
    // Constant depth never reads the map.
    DepthSelector constant(DepthMode::constant);
    constant.setDesired(f);
    EXPECT_TRUE(constant.select(f).empty());
  }
}

TEST(DepthMode, HolesAndEmptyPixelsBecomeFiniteDepthsByTheDocumentedRule) {
  // docs/derivation.md [depth-holes], [no-surface-depth]: a plane at 0.5 m
  // with one hole, a band of nothing at the right (u >= 9), and a hole in it.
  std::vector<float> depth(12 * 10, 0.5f);
  for (int v = 0; v < 10; ++v)
    for (int u = 9; u < 12; ++u) depth[v * 12 + u] = std::numeric_limits<float>::infinity();
  depth[3 * 12 + 2] = 0;
  depth[5 * 12 + 11] = 0;
  std::vector<std::uint8_t> image(12 * 10, 100);
  const Frame f{GreyView(image.data(), 12, 10), DepthView(depth.data(), 12, 10), 0.8};
  DepthSelector raw(DepthMode::exact, DepthEdgeOptions{0, 0, 1.05, 8});
  const DepthView z = raw.select(f).view();
  EXPECT_FLOAT_EQ(z(2, 3), 0.5f);  // filled from the surface around it
  EXPECT_FLOAT_EQ(z(11, 5), 0.5f);  // beside nothing: the farthest surface measured
  EXPECT_GT(z(10, 0), 1e5f);
  for (int v = 0; v < 10; ++v)
    for (int u = 0; u < 12; ++u) EXPECT_TRUE(std::isfinite(z(u, v)) && z(u, v) > 0) << u << ", " << v;
  // The edge rule (on by default) gives the near depth to the empty pixels
  // next to the plane's edge, and leaves the others far.
  DepthSelector edges(DepthMode::exact);
  EXPECT_EQ(edges.edges().edge_radius, 1);
  const DepthView e = edges.select(f).view();
  EXPECT_FLOAT_EQ(e(9, 2), 0.5f);
  EXPECT_GT(e(10, 2), 1e5f);
  EXPECT_FLOAT_EQ(e(8, 2), 0.5f);
  EXPECT_THROW(DepthSelector(DepthMode::exact, DepthEdgeOptions{-1, 6, 1.05, 8}), InvalidArgument);
  EXPECT_THROW(DepthSelector(DepthMode::exact, DepthEdgeOptions{1, 6, 1.0, 8}), InvalidArgument);
}

TEST(DepthMode, ExactDepthFollowsTheRenderedImagesBetterThanConstantZ) {
  HistogramGridOptions grid;  // the histvs default: cos2 windows, kernel form
  grid.bins = 16;
  PhotometricOptions photometric;
  struct Scene {
    const char* name;
    sim::SceneDescription d;
    bool box;
  };
  for (const Scene& scene : {Scene{"box 0.3", boxScene(), true}, Scene{"relief 0.2", reliefScene(), false}})
    for (const Pose& at : {Pose::Identity(), offGoal()}) {
      std::array<sim::FidelityReport, 3> h;
      std::array<sim::PhotometricFidelity, 3> p;
      const DepthMode modes[] = {DepthMode::constant, DepthMode::exact, DepthMode::desired};
      for (int m = 0; m < 3; ++m) {
        const sim::FidelityCase c = nonPlanarCase(scene.d, modes[m], at);
        h[m] = sim::measureFidelity(c, grid);
        // L_I is a first-order model of each pixel: it holds over about a
        // pixel of motion on a textured scene, the histograms' over several.
        sim::FidelityCase one_pixel = c;
        one_pixel.step_pixels = 1;
        p[m] = sim::measurePhotometricFidelity(one_pixel, photometric);
        std::printf("  %-10s %-8s %-8s | histogram bin-residual J cos %.3f ratio %.3f | photometric L cos %.3f "
                    "ratio %.3f\n",
                    scene.name, at.isApprox(Pose::Identity()) ? "goal" : "off-goal", toString(modes[m]).c_str(),
                    h[m].overall_bins.cosine, h[m].overall_bins.norm_ratio, p[m].overall.cosine,
                    p[m].overall.norm_ratio);
      }
      // Depth enters the translation columns only (docs/derivation.md [point-motion]): judge those.
      const Translation hc = translation(h[0].bins), he = translation(h[1].bins);
      const Translation pc = translation(p[0].axis), pe = translation(p[1].axis);
      std::printf("  %-10s translation columns: histogram cos %.3f -> %.3f, |ratio - 1| %.3f -> %.3f; "
                  "photometric cos %.3f -> %.3f, |ratio - 1| %.3f -> %.3f (constant -> exact)\n",
                  scene.name, hc.cosine, he.cosine, hc.ratio_error, he.ratio_error, pc.cosine, pe.cosine,
                  pc.ratio_error, pe.ratio_error);
      EXPECT_GE(h[1].overall_bins.cosine, 0.95) << scene.name;
      EXPECT_GT(he.cosine, hc.cosine) << scene.name;
      // On the relief the windows average its depth out and the constant
      // already has the scale right; on the box it does not.
      EXPECT_LE(he.ratio_error, hc.ratio_error + 0.005) << scene.name;
      if (scene.box) {
        EXPECT_LT(he.ratio_error, 0.6 * hc.ratio_error) << scene.name;
      }
      // The photometric maps take the occlusion-edge rule at the 3-px reach
      // of ViSP's filter (docs/derivation.md [photometric-edge]), which moves
      // a band of the Klimt plane around the box with the box: its cosine
      // ties with the constant's (0.928 against 0.929 at the goal) while its
      // norm error falls (0.27 to 0.17).
      EXPECT_GE(pe.cosine, pc.cosine - 0.002) << scene.name;
      EXPECT_LT(pe.ratio_error, pc.ratio_error) << scene.name;
      EXPECT_GE(p[1].overall.cosine, 0.9) << scene.name;
    }
}

TEST(DepthMode, TheLowLevelFeaturesPrepareARawMapAsTheExactModeDoes) {
  // docs/usage.md: a raw map handed to HistogramGrid or Photometric is
  // prepared as the exact mode prepares it, so the low-level path gives what
  // the servo's features give, never the map as it came. The box scene's map
  // with a band of holes (0) and a band of nothing (+inf).
  const sim::RaycastScene scene(boxScene());
  sim::RaycastRendering r;
  const CameraParameters cam{386.0, 386.0, 160.0, 120.0};
  renderRaycast(scene, poseFromVector((Vector6d() << 0.01, 0, kDistance, 0, 0, 0).finished()), cam, 320, 240, {}, r);
  cv::Mat raw = r.depth.clone();
  raw(cv::Rect(0, 100, 320, 6)).setTo(0.0f);
  raw(cv::Rect(300, 0, 20, 240)).setTo(std::numeric_limits<float>::infinity());
  const GreyView image(r.image.ptr<std::uint8_t>(), 320, 240);
  const DepthView raw_view(raw.ptr<float>(), 320, 240);
  const Frame frame{image, raw_view, kDistance};

  HistogramGrid low({}, cam, 320, 240), mode({}, cam, 320, 240);
  low.compute(image, raw_view);
  DepthSelector exact(DepthMode::exact);
  const PreparedDepthView prepared = exact.select(frame);
  mode.compute(image, prepared);
  EXPECT_TRUE(low.histograms() == mode.histograms());
  EXPECT_TRUE(low.histogramJacobian() == mode.histogramJacobian());
  // The preparation changed the map (holes, nothing, the box's edges), so
  // reading it raw would not have given this.
  int changed = 0;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) changed += prepared.view()(u, v) != raw_view(u, v);
  EXPECT_GT(changed, 6 * 320 + 20 * 240);

  Photometric ph({}, cam, 320, 240);
  ph.setDesired(image);
  DepthSelector photometric(DepthMode::exact, widenedToReach({}, kernels::gradientRadius(PhotometricOptions{}.gradient)));
  const NormalEquations a = ph.normalEquations(image, raw_view), b = ph.normalEquations(image, photometric.select(frame));
  EXPECT_TRUE(a.H == b.H);
  EXPECT_TRUE(a.g == b.g);
  // A NaN is still refused, with its pixel.
  raw.at<float>(7, 11) = std::nanf("");
  try {
    low.compute(image, raw_view);
    FAIL() << "a NaN depth was read";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("(11, 7)"), std::string::npos) << e.what();
  }
}
