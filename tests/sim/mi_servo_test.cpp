// Mutual-information servoing in closed loop, judged on the true pose error.
#include <gtest/gtest.h>

#include <cstdio>

#include "histvs_sim/scenarios/scenario_run.hpp"

using namespace histvs;

namespace {

ServoSummary run(const std::string& scenario, const std::string& method, const Vector6d* init = nullptr) {
  sim::Scenario s = sim::scenario(scenario);
  s.method = histvs::method(method);
  if (init) s.init = *init;
  const ServoSummary r = sim::runScenario(s).summary;
  std::printf("  %s, %s: %s\n", scenario.c_str(), method.c_str(), r.briefReport().c_str());
  return r;
}

// The paper's servo on the Klimt scenes: its Hessian, the curvature of MI's
// sharp peak, makes the Newton step some 30 times too short
// (MiFidelity.PaperFormAgainstTheRenderedImages), and from the preset's
// offset the camera barely moves before the stall rule ends the run.
TEST(MiServo, ThePapersServoBarelyMovesOnKlimt) {
  const ServoSummary r = run("paper-4dof", "mi");
  EXPECT_FALSE(r.success);
  EXPECT_GT(r.final_error.translation_m, 0.5 * r.initial_error.translation_m);
}

TEST(MiServo, CoarseToFineConvergesOnThePaperPreset) {
  const ServoSummary r = run("paper-4dof", "mi-coarse-to-fine");
  EXPECT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.switch_iterations.size(), 1u);
  EXPECT_GT(r.switch_iterations[0], 0) << "the blurred stage never handed over";
}

}  // namespace
