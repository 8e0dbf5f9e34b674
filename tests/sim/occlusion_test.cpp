// Scenes with large depth jumps (issue 14): objects floating before a far
// wall, a slanted wall or nothing. The interaction matrices of each depth
// variant against central differences of re-rendered images, and the
// simulator's handling of pixels that see nothing.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>

#include "histvs/error.hpp"
#include "histvs_sim/scenarios/occlusion_fidelity.hpp"
#include "histvs_sim/scenarios/scenario_run.hpp"

using namespace histvs;

namespace {

sim::OcclusionFidelityResult measure(const sim::OcclusionSceneSpec& scene, const char* variant, bool off_goal = false) {
  const sim::OcclusionFidelityCase c{scene, 0.5, off_goal, sim::parseDepthVariant(variant)};
  const sim::OcclusionFidelityResult r = sim::measureOcclusionFidelity(c);
  std::printf("  %-20s %-8s %-12s | histogram J cos %.3f ratio %.3f | photometric L cos %.3f ratio %.3f\n",
              scene.name().c_str(), off_goal ? "off-goal" : "goal", variant, r.histogram.overall_bins.cosine,
              r.histogram.overall_bins.norm_ratio, r.photometric.overall.cosine, r.photometric.overall.norm_ratio);
  return r;
}

sim::Scenario floating(const sim::OcclusionSceneSpec& spec, double distance = 0.5) {
  sim::Scenario s = sim::scenario("paper-nonplanar");
  s.scene.raycast_scene = std::make_shared<const sim::RaycastScene>(sim::occlusionScene(spec, distance), 1);
  s.scene.scene_name = spec.name();
  s.scene.distance_m = s.scene.constant_z = 0.5;
  return s;
}

}  // namespace

TEST(OcclusionScenes, NamesAndFamilies) {
  EXPECT_EQ((sim::OcclusionSceneSpec{sim::Backdrop::wall, 1.5, true}.name()), "wall-1.5-textured");
  EXPECT_EQ((sim::OcclusionSceneSpec{sim::Backdrop::nothing, 0, false}.name()), "nothing-flat");
  const auto f =
      sim::occlusionFamilies({sim::Backdrop::wall, sim::Backdrop::slanted, sim::Backdrop::nothing}, {1.5, 3, 10, 30});
  EXPECT_EQ(f.size(), 12u);  // 4 ratios x 2 textures, one slanted wall x 2, nothing x 2
  EXPECT_THROW(sim::parseBackdrop("sky"), InvalidArgument);
  EXPECT_THROW(sim::occlusionScene({sim::Backdrop::wall, 1.1, true}, 0.5), InvalidArgument);
  EXPECT_THROW(sim::parseDepthVariant("exact-r1x"), InvalidArgument);
  EXPECT_THROW(sim::parseDepthVariant("exact-r17"), InvalidArgument);
  EXPECT_EQ(sim::parseDepthVariant("exact").edge_radius, -1);
  EXPECT_EQ(sim::parseDepthVariant("desired-raw").edge_radius, 0);
  EXPECT_EQ(sim::parseDepthVariant("exact-r3").name(), "exact-r3");
}

TEST(OcclusionScenes, AViewBeforeNothingRunsAndAViewOfAlmostNothingIsRefused) {
  // Before nothing: about 60% of the desired view is the uniform background.
  sim::Scenario s = floating({sim::Backdrop::nothing, 0, true});
  setDepthMode(s.method, DepthMode::exact);
  s.stop.max_iterations = 3;
  const sim::ScenarioRun run = sim::runScenario(s);
  EXPECT_EQ(run.summary.iterations, 3);
  // The same objects from 4 m: they fill a few percent of the view.
  sim::Scenario far = floating({sim::Backdrop::nothing, 0, true});
  far.scene.distance_m = far.scene.constant_z = 4.0;
  try {
    sim::runScenario(far);
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("sees too little"), std::string::npos) << e.what();
  }
}

// The histogram Jacobian of the exact map with the edge rule against the
// constant Z and the map as rendered, where the derivation says the raw map
// errs (docs/derivation.md [central-difference-error]). Measured (goal):
// wall-3-textured 0.974 / 0.921 / 0.951, wall-30-flat 0.985 / 0.886 / 0.929,
// slanted-3-flat 0.991 / 0.949 / 0.957 (exact / constant / raw).
static void expectTheEdgeRuleBeatsConstantDepthAndTheRawMap(const sim::OcclusionSceneSpec& scene) {
  const auto constant = measure(scene, "constant"), exact = measure(scene, "exact"), raw = measure(scene, "exact-raw");
  const double c = constant.histogram.overall_bins.cosine, e = exact.histogram.overall_bins.cosine;
  EXPECT_GE(e, 0.96);
  EXPECT_GT(e, c + 0.02);
  EXPECT_GT(e, raw.histogram.overall_bins.cosine + 0.01);
  EXPECT_NEAR(exact.histogram.overall_bins.norm_ratio, 1.0, 0.05);
  // L_I: the owning surface's depth at the silhouettes beats one Z.
  EXPECT_GT(exact.photometric.overall.cosine, constant.photometric.overall.cosine + 0.02);
  EXPECT_GE(exact.photometric.overall.cosine, raw.photometric.overall.cosine);
}

TEST(OcclusionFidelity, BeforeAWallAtThreeTimesTheEdgeRuleBeatsConstantDepthAndTheRawMap) {
  expectTheEdgeRuleBeatsConstantDepthAndTheRawMap({sim::Backdrop::wall, 3, true});
}
TEST(OcclusionFidelity, BeforeAWallAtThirtyTimesTheEdgeRuleBeatsConstantDepthAndTheRawMap) {
  expectTheEdgeRuleBeatsConstantDepthAndTheRawMap({sim::Backdrop::wall, 30, false});
}
TEST(OcclusionFidelity, BeforeASlantedWallTheEdgeRuleBeatsConstantDepthAndTheRawMap) {
  expectTheEdgeRuleBeatsConstantDepthAndTheRawMap({sim::Backdrop::slanted, 3, false});
}

// Before nothing the rendered map is worse than one constant Z, as the user
// of issue 14 measured (0.931 against 0.997), and the rule repairs it
// (0.997): constant Z_F is exact before a uniform background
// (docs/derivation.md [constant-depth-error]), so that is the bar.
static void expectTheRuleRepairsTheRawMapBeforeNothing(bool off) {
  const sim::OcclusionSceneSpec scene{sim::Backdrop::nothing, 0, true};
  const auto constant = measure(scene, "constant", off), exact = measure(scene, "exact", off);
  const auto raw = measure(scene, "exact-raw", off);
  EXPECT_LT(raw.histogram.overall_bins.cosine, 0.95);
  EXPECT_GE(exact.histogram.overall_bins.cosine, constant.histogram.overall_bins.cosine);
  EXPECT_GE(exact.histogram.overall_bins.cosine, 0.99);
  EXPECT_NEAR(exact.histogram.overall_bins.norm_ratio, 1.0, 0.03);
  // Measured 0.898 / 0.899 at the goal and off it: a tie.
  EXPECT_GE(exact.photometric.overall.cosine, constant.photometric.overall.cosine - 0.01);
  EXPECT_GT(exact.photometric.overall.cosine, raw.photometric.overall.cosine + 0.05);
}

TEST(OcclusionFidelity, BeforeNothingTheRawMapLosesToConstantDepthAndTheRuleRepairsIt) {
  expectTheRuleRepairsTheRawMapBeforeNothing(false);
}
TEST(OcclusionFidelity, BeforeNothingOffTheGoalTheRuleRepairsTheRawMapToo) {
  expectTheRuleRepairsTheRawMapBeforeNothing(true);
}

// Off the goal (about 5 px of silhouette motion) the desired map needs its
// wider radius (docs/derivation.md [desired-edge-radius]): measured 0.997
// with 6 px, 0.897 with 1 px, on flat objects before nothing.
TEST(OcclusionFidelity, OffTheGoalTheDesiredMapNeedsItsWiderRadius) {
  const sim::OcclusionSceneSpec scene{sim::Backdrop::nothing, 0, false};
  const auto wide = measure(scene, "desired", true), narrow = measure(scene, "desired-r1", true);
  EXPECT_GE(wide.histogram.overall_bins.cosine, 0.99);
  EXPECT_LT(narrow.histogram.overall_bins.cosine, 0.95);
}
