// Scenes with large depth jumps (issue 14): objects floating before a far
// wall, a slanted wall or nothing. The interaction matrices of each depth
// variant against central differences of re-rendered images, and the
// simulator's handling of pixels that see nothing.
#include <gtest/gtest.h>

#include <cstdio>
#include <limits>

#include "histvs/error.hpp"
#include "histvs_sim/occlusion_fidelity.hpp"
#include "histvs_sim/scenario_run.hpp"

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
  s.raycast_scene = std::make_shared<const sim::RaycastScene>(sim::occlusionScene(spec, distance), 1);
  s.scene_name = spec.name();
  s.distance_m = s.constant_z = 0.5;
  return s;
}

}  // namespace

TEST(OcclusionScenes, NamesAndFamilies) {
  EXPECT_EQ((sim::OcclusionSceneSpec{sim::Backdrop::wall, 1.5, true}.name()), "wall-1.5-textured");
  EXPECT_EQ((sim::OcclusionSceneSpec{sim::Backdrop::nothing, 0, false}.name()), "nothing-flat");
  const auto f = sim::occlusionFamilies({sim::Backdrop::wall, sim::Backdrop::slanted, sim::Backdrop::nothing},
                                        {1.5, 3, 10, 30});
  EXPECT_EQ(f.size(), 12u);  // 4 ratios x 2 textures, one slanted wall x 2, nothing x 2
  EXPECT_THROW(sim::parseBackdrop("sky"), InvalidArgument);
  EXPECT_THROW(sim::occlusionScene({sim::Backdrop::wall, 1.1, true}, 0.5), InvalidArgument);
  EXPECT_THROW(sim::parseDepthVariant("exact-r1x"), InvalidArgument);
  EXPECT_EQ(sim::parseDepthVariant("desired-raw").edge_radius, 0);
  EXPECT_EQ(sim::parseDepthVariant("exact-r3").name(), "exact-r3");
}

TEST(OcclusionScenes, AViewBeforeNothingRunsAndAViewOfAlmostNothingIsRefused) {
  // Before nothing: about 60% of the desired view is the uniform background.
  sim::Scenario s = floating({sim::Backdrop::nothing, 0, true});
  s.histogram.depth = s.photometric.depth = DepthMode::exact;
  s.servo.max_iterations = 3;
  const sim::ScenarioRun run = sim::runScenario(s);
  EXPECT_EQ(run.summary.iterations, 3);
  // The same objects from 4 m: they fill a few percent of the view.
  sim::Scenario far = floating({sim::Backdrop::nothing, 0, true});
  far.distance_m = far.constant_z = 4.0;
  try {
    sim::runScenario(far);
    FAIL() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("sees too little"), std::string::npos) << e.what();
  }
}
