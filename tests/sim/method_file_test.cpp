// A method as a file: toJson(Method) read back by methodFromJson gives the
// same method (its JSON, and the same closed loop bit for bit), a file may
// give only what it changes, bad keys and values are sentences naming
// their place (the CLI's --method-file: tests/cli/method_file_cli_test.cpp).
#include "histvs/method_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "histvs/error.hpp"
#include "histvs/report.hpp"
#include "histvs_sim/scenario.hpp"
#include "histvs_sim/scenario_run.hpp"

namespace histvs {
namespace {

TEST(MethodFile, EveryNamedMethodRoundTripsThroughItsJson) {
  for (const std::string& name : methodNames()) {
    for (bool adaptive : {false, true}) {
      Method m = method(name);
      m.control.adaptive_mu = adaptive;
      const nlohmann::json j = toJson(m);
      const Method back = methodFromJson(j);
      EXPECT_EQ(toJson(back), j) << name;
      // Through text too, as a file holds it.
      EXPECT_EQ(toJson(methodFromJson(nlohmann::json::parse(j.dump(2)))), j) << name;
    }
  }
}

TEST(MethodFile, AMethodReadBackRunsTheSameLoopBitForBit) {
  for (const char* name : {kDefaultMethod, "robust", "orientation-zncc", "mi-coarse-to-fine"}) {
    sim::Scenario s = sim::scenario("paper-6dof");
    s.method = method(name);
    s.stop.max_iterations = 40;
    const sim::ScenarioRun a = sim::runScenario(s);
    s.method = methodFromJson(toJson(method(name)));
    const sim::ScenarioRun b = sim::runScenario(s);
    ASSERT_EQ(a.summary.records.size(), b.summary.records.size()) << name;
    for (std::size_t i = 0; i < a.summary.records.size(); ++i) {
      ASSERT_EQ(a.summary.records[i].velocity, b.summary.records[i].velocity) << name << " iteration " << i;
      ASSERT_EQ(a.summary.records[i].feature_error, b.summary.records[i].feature_error) << name << " iteration " << i;
    }
  }
}

TEST(MethodFile, AFileGivesOnlyWhatItChanges) {
  const Method m = methodFromJson(nlohmann::json::parse(R"({
    "stages": [{"kind": "histogram", "bins": 8, "grid": [4, 3], "depth_edges": {"hole_radius": 2}},
               {"kind": "photometric", "control": {"mu": 1e-4}}],
    "control": {"lambda": 10}})"));
  ASSERT_EQ(m.stages.size(), 2u);
  EXPECT_EQ(m.stages[0].histogram.grid.bins, 8);
  EXPECT_EQ(m.stages[0].histogram.grid.grid_x, 4);
  EXPECT_EQ(m.stages[0].histogram.grid.grid_y, 3);
  EXPECT_EQ(m.stages[0].histogram.depth_edges.hole_radius, 2);
  EXPECT_EQ(m.stages[0].histogram.depth_edges.edge_radius, DepthEdgeOptions{}.edge_radius);
  EXPECT_EQ(m.stages[0].histogram.grid.window, HistogramGridOptions{}.window);
  ASSERT_TRUE(m.stages[1].control.has_value());
  EXPECT_DOUBLE_EQ(m.stages[1].control->mu, 1e-4);
  EXPECT_DOUBLE_EQ(m.control.lambda, 10);
  EXPECT_DOUBLE_EQ(m.control.mu, ControlOptions{}.mu);
}

void expectRefused(const char* json, const std::string& words) {
  try {
    methodFromJson(nlohmann::json::parse(json));
    ADD_FAILURE() << "accepted " << json;
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
  }
}

TEST(MethodFile, BadKeysAndValuesAreSentencesNamingTheirPlace) {
  expectRefused(R"({"stages": [{"kind": "histogram", "binz": 8}]})", "stage 1 (histogram): no option is called 'binz'");
  expectRefused(R"({"stages": [{"kind": "histogram"}, {"kind": "photometric", "depth_edges": {"edge_ratio": "x"}}]})",
                "stage 2 (photometric), depth_edges: 'edge_ratio' must be a finite number");
  expectRefused(R"({"stages": [{"kind": "histogram", "bins": 1}]})", "stage 1 (histogram): Histogram bins");
  expectRefused(R"({"stages": [{"kind": "histogram", "bins": 2.5}]})", "'bins' must be a whole number, got 2.5");
  expectRefused(R"({"stages": [{"kind": "histogram", "window": "square"}]})", "square");
  expectRefused(R"({"stages": [{"kind": "histogram", "interaction": "now"}]})", "'desired' or 'current', got 'now'");
  expectRefused(R"({"stages": [{"kind": "zncc", "tiles": [8]}]})", "'tiles' must be two whole numbers");
  expectRefused(R"({"stages": [{"kind": "sift"}]})", "sift");
  expectRefused(R"({"stages": [{"bins": 8}]})", "must say its \"kind\"");
  expectRefused(R"({"stages": []})", "must list its \"stages\"");
  expectRefused(R"({"stages": [{"kind": "histogram"}], "control": {"lambda": -1}})", "lambda");
  expectRefused(R"({"stages": [{"kind": "histogram"}], "swtich": {}})", "no option is called 'swtich'");
  expectRefused(R"([1, 2])", "must be a JSON object");
}

}  // namespace
}  // namespace histvs
