// Closed loops judged against the true pose error, which the simulator knows.
#include <gtest/gtest.h>

#include "histvs/error.hpp"
#include "histvs_sim/scenarios/scenario_run.hpp"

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
  EXPECT_TRUE(r.success);
  // Ended by a rule on image information, as a robot's servo must.
  EXPECT_TRUE(r.termination == ServoStatus::stalled || r.termination == ServoStatus::converged)
      << toString(r.termination) << ": " << r.message;
  // The record follows the true error down.
  EXPECT_NEAR(r.records.front().translation_error_m, r.initial_error.translation_m, 1e-12);
  EXPECT_LT(r.records.back().translation_error_m, 1e-3);
}

}  // namespace

TEST(ClosedLoop, Paper4DofConverges) { expectConverges("paper-4dof"); }
TEST(ClosedLoop, Paper6DofConverges) { expectConverges("paper-6dof"); }
// Ray-cast box 15 cm out of the plane, features at the paper's constant Z.
TEST(ClosedLoop, PaperNonplanarConvergesWithConstantDepth) { expectConverges("paper-nonplanar"); }
TEST(ClosedLoop, VispPhotometricConverges) { expectConverges("visp-photometric"); }

TEST(ClosedLoop, ADivergentSetUpIsReportedAsNotConverged) {
  sim::Scenario s = sim::scenario("paper-4dof");
  s.stop.max_iterations = 5;
  const sim::ScenarioRun run = sim::runScenario(s);
  EXPECT_FALSE(run.summary.success);
  EXPECT_EQ(run.summary.termination, ServoStatus::iteration_limit);
  EXPECT_EQ(run.summary.iterations, 5);
}

TEST(ClosedLoop, WideSixDofConvergesToPhotometricPrecisionWherePhotometricServoingFails) {
  sim::Scenario s = sim::scenario("wide-6dof");
  const sim::ScenarioRun run = sim::runScenario(s);
  std::printf("  wide-6dof: %s\n", run.summary.briefReport().c_str());
  EXPECT_GT(run.summary.initial_error.translation_m, 0.15);
  EXPECT_GT(run.summary.initial_error.rotation_deg, 15.0);
  EXPECT_LT(run.summary.final_error.translation_m, 1e-4);
  EXPECT_LT(run.summary.final_error.rotation_deg, 0.01);
  // The switch to the photometric stage happened, on image information,
  // and is visible in the records.
  ASSERT_EQ(run.summary.switch_iterations.size(), 1u);
  const int sw = run.summary.switch_iterations[0];
  EXPECT_GT(sw, 0);
  EXPECT_EQ(run.summary.records[sw - 1].stage, 0);
  EXPECT_EQ(run.summary.records[sw - 1].status, ServoStatus::stage_switched);
  EXPECT_EQ(run.summary.records[sw].stage, 1);

  s.method = method("photometric");
  const sim::ScenarioRun photometric = sim::runScenario(s);
  std::printf("  wide-6dof, photometric alone: %s\n", photometric.summary.briefReport().c_str());
  EXPECT_FALSE(photometric.summary.success);
}

TEST(ClosedLoop, AdaptiveDampingConvergesAndValidates) {
  sim::Scenario s = sim::scenario("paper-6dof");
  s.method.control.adaptive_mu = true;
  s.method.control.mu = 0.1;
  const sim::ScenarioRun run = sim::runScenario(s);
  EXPECT_TRUE(run.summary.success) << run.summary.briefReport();
  s.method.control.mu_decrease = 0;
  EXPECT_THROW(sim::runScenario(s), InvalidArgument);
}
