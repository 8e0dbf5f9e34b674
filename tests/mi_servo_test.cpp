// Mutual-information servoing in closed loop, judged on the true pose error.
#include <gtest/gtest.h>

#include <cstdio>

#include "histvs_sim/scenario_run.hpp"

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

TEST(MiServo, ConvergesOnThePaperPresets) {
  for (const char* scenario : {"paper-4dof", "paper-6dof"}) {
    const ServoSummary r = run(scenario, "mi");
    EXPECT_TRUE(r.success) << scenario << ": " << r.message;
  }
}

TEST(MiServo, ConvergesOnTheVispScene) {
  Vector6d init;
  init << 0.02, -0.015, 0.01, 2 * M_PI / 180, -1.5 * M_PI / 180, 3 * M_PI / 180;
  const ServoSummary r = run("visp-photometric", "mi", &init);
  EXPECT_TRUE(r.success) << r.message;
}

}  // namespace
