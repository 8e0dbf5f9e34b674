// Closed loops judged against the true pose error, which the simulator knows.
#include <gtest/gtest.h>

#include "histvs_sim/scenario_run.hpp"

using namespace histvs;

namespace {

void expectConverges(const std::string& name) {
  const sim::Scenario s = sim::scenario(name);
  const sim::ScenarioRun run = sim::runScenario(s);
  const ServoSummary& r = run.summary;
  std::printf("  %s: %s\n", name.c_str(), r.briefReport().c_str());
  ASSERT_TRUE(r.pose_known);
  EXPECT_GT(r.initial_error.translation_m, 0.02);
  EXPECT_LT(r.final_error.translation_m, 1e-3) << name;
  EXPECT_LT(r.final_error.rotation_deg, 0.1) << name;
  EXPECT_TRUE(r.converged);
  EXPECT_NE(r.stop_reason, "iteration limit");
  // The record follows the true error down.
  EXPECT_NEAR(r.records.front().translation_error_m, r.initial_error.translation_m, 1e-12);
  EXPECT_LT(r.records.back().translation_error_m, 1e-3);
}

}  // namespace

TEST(ClosedLoop, Paper4DofConverges) { expectConverges("paper-4dof"); }
TEST(ClosedLoop, Paper6DofConverges) { expectConverges("paper-6dof"); }
TEST(ClosedLoop, VispPhotometricConverges) { expectConverges("visp-photometric"); }

TEST(ClosedLoop, ADivergentSetUpIsReportedAsNotConverged) {
  sim::Scenario s = sim::scenario("paper-4dof");
  s.servo.max_iterations = 5;
  const sim::ScenarioRun run = sim::runScenario(s);
  EXPECT_FALSE(run.summary.converged);
  EXPECT_EQ(run.summary.stop_reason, "iteration limit");
  EXPECT_EQ(run.summary.iterations, 5);
}
