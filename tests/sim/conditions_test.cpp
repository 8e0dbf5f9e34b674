// Study conditions: each sets its own part of the perturbations, and
// conditions on different parts combine into exactly what each sets alone.
#include <gtest/gtest.h>

#include <algorithm>

#include "histvs/error.hpp"
#include "histvs_sim/plant/conditions.hpp"

namespace {

using histvs::sim::applyCondition;
using histvs::sim::Scenario;

Scenario with(const std::string& condition) {
  Scenario s;
  applyCondition(s, condition);
  return s;
}

std::string refusal(const std::string& condition) {
  try {
    with(condition);
  } catch (const histvs::InvalidArgument& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(Conditions, ACombinationHoldsWhatEachPartSetsAlone) {
  const Scenario occ = with("occlusion"), light = with("lighting"), noise = with("noise");
  const Scenario both = with("occlusion+lighting"), three = with("noise+lighting+occlusion");
  for (const Scenario* s : {&both, &three}) {
    EXPECT_EQ(s->perturb.occluder.area_fraction, occ.perturb.occluder.area_fraction);
    EXPECT_EQ(s->perturb.occluder.start_iteration, occ.perturb.occluder.start_iteration);
    EXPECT_EQ(s->perturb.occluder.velocity_x_px, occ.perturb.occluder.velocity_x_px);
    EXPECT_EQ(s->perturb.lighting.gain, light.perturb.lighting.gain);
    EXPECT_EQ(s->perturb.lighting.offset, light.perturb.lighting.offset);
    EXPECT_EQ(s->perturb.lighting.ramp, light.perturb.lighting.ramp);
    EXPECT_EQ(s->perturb.lighting.start_iteration, light.perturb.lighting.start_iteration);
  }
  EXPECT_EQ(both.perturb.noise.sigma, 0);
  EXPECT_EQ(three.perturb.noise.sigma, noise.perturb.noise.sigma);
  EXPECT_GT(occ.perturb.occluder.area_fraction, 0);
  EXPECT_EQ(occ.perturb.lighting.gain, 1);  // a single condition sets nothing else
  EXPECT_EQ(light.perturb.occluder.area_fraction, 0);
}

TEST(Conditions, ApplyingReplacesWhatTheScenarioHeld) {
  Scenario s = with("occlusion+noise");
  applyCondition(s, "exposure");
  EXPECT_EQ(s.perturb.occluder.area_fraction, 0);
  EXPECT_EQ(s.perturb.noise.sigma, 0);
  EXPECT_EQ(s.perturb.lighting.gain, 1.2);
  applyCondition(s, "nominal");
  EXPECT_FALSE(s.perturb.any());
}

TEST(Conditions, CanonicalNamesFollowTheTable) {
  EXPECT_EQ(histvs::sim::canonicalCondition("lighting+occlusion"), "occlusion+lighting");
  EXPECT_EQ(histvs::sim::canonicalCondition("noise"), "noise");
  const std::vector<std::string> pairs = histvs::sim::conditionPairs();
  // 9 conditions; the 8 perturbations make 28 pairs, less exposure+lighting (both the lighting) and the
  // three pairs of ring-light, specular and shadow (all the light).
  EXPECT_EQ(pairs.size(), 9u + 24u);
  EXPECT_NE(std::find(pairs.begin(), pairs.end(), "noise+specular"), pairs.end());
  EXPECT_EQ(std::find(pairs.begin(), pairs.end(), "ring-light+specular"), pairs.end());
  EXPECT_NE(std::find(pairs.begin(), pairs.end(), "occlusion+lighting"), pairs.end());
  EXPECT_EQ(std::find(pairs.begin(), pairs.end(), "exposure+lighting"), pairs.end());
  for (const std::string& p : pairs) EXPECT_EQ(histvs::sim::canonicalCondition(p), p);
  const std::vector<std::string> expanded = histvs::sim::expandConditions({"lighting+noise", "pairs"});
  EXPECT_EQ(expanded.front(), "lighting+noise");
  EXPECT_EQ(expanded.size(), 1 + pairs.size());
}

TEST(Conditions, BadCombinationsAreSentencesNamingThePart) {
  EXPECT_NE(refusal("exposure+lighting").find("exposure and lighting, which both set the lighting"), std::string::npos)
      << refusal("exposure+lighting");
  EXPECT_NE(refusal("nominal+noise").find("nominal, which is no perturbation"), std::string::npos);
  EXPECT_NE(refusal("noise+noise").find("names noise twice"), std::string::npos);
  EXPECT_NE(refusal("occlusion+fog").find("Unknown condition 'fog' in 'occlusion+fog'"), std::string::npos)
      << refusal("occlusion+fog");
  EXPECT_NE(refusal("occlusion+").find("empty part"), std::string::npos);
  EXPECT_NE(refusal("fog").find("Unknown condition 'fog'; known conditions: nominal, occlusion"), std::string::npos)
      << refusal("fog");
}

