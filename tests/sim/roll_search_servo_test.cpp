// The roll search in closed loop (docs/derivation.md [roll-search]), judged
// on the true pose: a start rolled by more than the grid's windows allow
// stalls far away without it and converges with it; a run that ends at the
// goal, converged or stalled on 8-bit images, is the same step for step.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "histvs/servo.hpp"
#include "histvs_sim/plant/conditions.hpp"
#include "histvs_sim/scenarios/scenario.hpp"
#include "histvs_sim/scenarios/scenario_run.hpp"
#include "histvs_sim/studies/draws.hpp"

namespace {

using namespace histvs;

// Draw `draw` of --draws-kind look-at --max-roll 180, seed 1.
sim::ScenarioRun lookAtRun(int draw, int tries) {
  sim::Scenario s = sim::scenario("look-at-plane");
  const double d = s.scene.distance_m;
  s.init = sim::lookAtOffset(sim::drawLookAt(1, draw, d, 1.0, 180), d);
  s.stop.max_iterations = 1000;
  s.stop.roll_search.tries = tries;
  return sim::runScenario(s);
}

// The first roll: the iteration it starts at and the turn it sends (deg).
std::pair<std::size_t, double> firstRoll(const ServoSummary& r, double dt) {
  std::size_t k = 0;
  while (k < r.records.size() && r.records[k].status != ServoStatus::rolling) ++k;
  const std::size_t start = k;
  double turned = 0;
  for (; k < r.records.size() && r.records[k].status == ServoStatus::rolling; ++k) {
    EXPECT_EQ(r.records[k].velocity.head<5>().norm(), 0.0) << "iteration " << k;  // w_z alone
    turned += r.records[k].velocity[5] * dt;
  }
  return {start, turned * 180 / M_PI};
}

void expectAtTheGoal(const ServoSummary& r) {
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_LT(r.final_error.translation_m, 1e-3);
  EXPECT_LT(r.final_error.rotation_deg, 0.1);
}

TEST(RollSearchLoop, ARolledStartThatStallsTurnsAndConverges) {
  const double dt = sim::scenario("look-at-plane").loop.dt;
  // Draw 4: 0.44 m and 122 deg from the goal, rolled by -117 deg. Without
  // the search it stalls 0.4 m away; with it the stall's view turned by a
  // multiple of 15 deg matches better, the camera turns by it, and the
  // servo converges.
  const ServoSummary without = lookAtRun(4, 0).summary;
  EXPECT_EQ(without.termination, ServoStatus::stalled) << without.message;
  EXPECT_GT(without.final_error.translation_m, 0.1);
  const ServoSummary with = lookAtRun(4, 3).summary;
  expectAtTheGoal(with);
  const auto [start, turned] = firstRoll(with, dt);
  // Until the stall it is the same run.
  ASSERT_LT(start, without.records.size());
  EXPECT_EQ(without.records[start].status, ServoStatus::stalled) << "iteration " << start;
  for (std::size_t j = 0; j < start; ++j) ASSERT_EQ(with.records[j].velocity, without.records[j].velocity) << j;
  EXPECT_NEAR(turned / 15, std::round(turned / 15), 1e-6) << turned;
  EXPECT_GT(std::abs(turned), 45);
  EXPECT_LT(std::abs(turned), 180);
}

TEST(RollSearchLoop, AStallNoTurnImprovesFarFromTheGoalTurnsByHalfATurn) {
  // Draw 27 stalls 0.15 m and 175 deg away where no turn of the view
  // matches better, with the first stage's error still high: a half turn,
  // which maps the grid onto itself, and the servo converges from there.
  const ServoSummary without = lookAtRun(27, 0).summary;
  EXPECT_EQ(without.termination, ServoStatus::stalled) << without.message;
  EXPECT_GT(without.final_error.rotation_deg, 150);
  const ServoSummary with = lookAtRun(27, 3).summary;
  expectAtTheGoal(with);
  EXPECT_NEAR(std::abs(firstRoll(with, sim::scenario("look-at-plane").loop.dt).second), 180, 1e-6);
}

TEST(RollSearchLoop, ARunThatEndsAtTheGoalIsUnchanged) {
  for (const char* name : {"paper-6dof", "visp-photometric"}) {
    sim::Scenario s = sim::scenario(name);
    s.stop.roll_search.tries = 0;
    const ServoSummary a = sim::runScenario(s).summary;
    s.stop.roll_search.tries = 3;
    const ServoSummary b = sim::runScenario(s).summary;
    EXPECT_TRUE(b.success) << name << ": " << b.message;
    EXPECT_EQ(a.termination, b.termination) << name;
    ASSERT_EQ(a.records.size(), b.records.size()) << name;
    for (std::size_t k = 0; k < a.records.size(); ++k)
      ASSERT_EQ(a.records[k].velocity, b.records[k].velocity) << name << ", iteration " << k;
  }
}

TEST(RollSearchLoop, AStallAtTheGoalUnderAShadowDoesNotTurn) {
  // Under noise and a cast shadow the robust method's coarse ZNCC stage
  // brings the camera to the goal, and the fine stage, which starts there,
  // stalls on the noise with its error near its first, under a flat roll
  // profile: what tells this from a false minimum is that a stage after the
  // first converged (derivation.md [half-turn]). Without that test the half
  // turn fires at the goal.
  sim::Scenario s = sim::scenario("paper-6dof");
  s.method = method("robust-histogram-orientation-zncc");
  sim::applyCondition(s, "noise+shadow");
  s.robot.robot.delay_frames = 1;
  s.robot.robot.limits = VelocityLimits::visp();
  s.init << 0.0930871043, 0.0156332779, -0.000313383345, -0.665115431 * M_PI / 180, -0.697169906 * M_PI / 180,
      1.13195251 * M_PI / 180;
  s.stop.max_iterations = 1000;
  const ServoSummary held = sim::runScenario(s).summary;
  expectAtTheGoal(held);
  for (const IterationRecord& r : held.records) ASSERT_NE(r.status, ServoStatus::rolling) << r.iteration;
  // Where the run goes after such a turn depends on the build's rounding
  // (a second half turn may bring it back): that the turn fires is the point.
  s.stop.roll_search.half_turn_progress = 1e-9;
  const ServoSummary turned = sim::runScenario(s).summary;
  EXPECT_TRUE(std::any_of(turned.records.begin(), turned.records.end(),
                          [](const IterationRecord& r) { return r.status == ServoStatus::rolling; }));
}

}  // namespace
