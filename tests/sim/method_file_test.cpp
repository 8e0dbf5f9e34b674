// A method as a file: toJson(Method) read back by methodFromJson gives the
// same method (its JSON, and the same closed loop bit for bit), a file may
// give only what it changes, bad keys and values are sentences naming
// their place; YAML files hold the same keys (histvs_sim/files/method_files.hpp)
// (the CLI's --method-file: tests/cli/method_file_cli_test.cpp).
#include "histvs/method_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "histvs/error.hpp"
#include "histvs/report.hpp"
#include "histvs_sim/files/method_files.hpp"
#include "histvs_sim/scenarios/scenario.hpp"
#include "histvs_sim/scenarios/scenario_run.hpp"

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
  EXPECT_EQ(m.stages[0].get<HistogramServoOptions>().bins, 8);
  EXPECT_EQ(m.stages[0].get<HistogramServoOptions>().grid_x, 4);
  EXPECT_EQ(m.stages[0].get<HistogramServoOptions>().grid_y, 3);
  EXPECT_EQ(m.stages[0].get<HistogramServoOptions>().depth_edges.hole_radius, 2);
  EXPECT_EQ(m.stages[0].get<HistogramServoOptions>().depth_edges.edge_radius, DepthEdgeOptions{}.edge_radius);
  EXPECT_EQ(m.stages[0].get<HistogramServoOptions>().window, HistogramGridOptions{}.window);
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

TEST(MethodFile, EveryNamedMethodRoundTripsThroughYamlAndJsonFiles) {
  const auto dir = std::filesystem::temp_directory_path() / "histvs-method-file-yaml";
  std::filesystem::create_directories(dir);
  for (const std::string& name : methodNames()) {
    Method m = method(name);
    m.switch_rule.translation = 0.0031;  // a number whose text must be kept exactly
    for (const char* file : {"m.yaml", "m.YML", "m.json"}) {
      const std::string path = (dir / file).string();
      sim::writeMethodFile(path, m);
      EXPECT_EQ(toJson(sim::readMethodFile(path)), toJson(m)) << name << " " << file;
    }
  }
  // YAML is what was written for .yaml, and a hand-written file gives only what it changes.
  std::ifstream written(dir / "m.yaml");
  std::string first;
  std::getline(written, first);
  EXPECT_EQ(first, "control:");
  {
    std::ofstream f(dir / "small.yaml");
    f << "# tuned by hand\nstages:\n  - kind: histogram\n    bins: 8\n    grid: [4, 3]\n    gradient: sobel\n"
         "  - {kind: photometric, control: {mu: 1e-4}}\ncontrol: {lambda: 10}\n";
  }
  const Method small = sim::readMethodFile((dir / "small.yaml").string());
  ASSERT_EQ(small.stages.size(), 2u);
  EXPECT_EQ(small.stages[0].get<HistogramServoOptions>().bins, 8);
  EXPECT_EQ(small.stages[0].get<HistogramServoOptions>().grid_x, 4);
  EXPECT_EQ(small.stages[0].get<HistogramServoOptions>().gradient, GradientFilter::sobel);
  EXPECT_EQ(small.stages[1].control->mu, 1e-4);
  EXPECT_EQ(small.control.lambda, 10.0);
  // Bad YAML names the file and the line; a quoted number is a word, which bins refuses.
  for (const auto& [text, said] : std::vector<std::pair<std::string, std::string>>{
           {"stages:\n  - kind: histogram\n    bins: [8\n", "line 4"},
           {"stages:\n  - kind: histogram\n    bins: \"8\"\n", "'bins' must be a whole number"}}) {
    {
      std::ofstream f(dir / "bad.yaml");
      f << text;
    }
    try {
      sim::readMethodFile((dir / "bad.yaml").string());
      ADD_FAILURE() << "accepted " << text;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find("bad.yaml"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(said), std::string::npos) << e.what();
    }
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace histvs
