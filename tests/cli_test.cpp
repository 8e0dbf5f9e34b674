// The histvs program: exit 0 on a converged run with its report written,
// exit 2 with a message on bad input.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

namespace {

struct Result {
  int code;
  std::string output;
};

Result run(const std::string& args) {
  const std::string cmd = std::string(HISTVS_CLI) + " " + args + " 2>&1";
  std::FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

std::string tempDir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("histvs-cli-test-" + name);
  std::filesystem::remove_all(d);
  return d.string();
}

}  // namespace

TEST(Cli, ServoWritesTheCompleteReport) {
  const std::string out = tempDir("report");
  const Result r = run("servo --scenario paper-4dof --quiet --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"summary.json", "trajectory.csv", "initial.png", "desired.png", "final.png",
                        "diff_initial.png", "diff_final.png"})
    EXPECT_TRUE(std::filesystem::exists(std::filesystem::path(out) / f)) << f;
  std::ifstream js(std::filesystem::path(out) / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  for (const char* k : {"scenario", "feature", "control", "converged", "iterations", "initial_translation_error_m",
                        "initial_rotation_error_deg", "final_translation_error_m", "final_rotation_error_deg",
                        "mean_feature_ms", "wall_time_s"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["scenario"], "paper-4dof");
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_LT(j["final_translation_error_m"].get<double>(), 1e-3);
  std::ifstream csv(std::filesystem::path(out) / "trajectory.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("iteration,time_s,vx,vy,vz,wx,wy,wz,feature_error,translation_error_m,rotation_error_deg", 0),
            0u);
}

TEST(Cli, BadInputExitsWithTwoAndAMessage) {
  const std::string out = tempDir("bad");
  const std::pair<std::string, std::string> cases[] = {
      {"--init 1,2,3", "--init"},
      {"--init 0,0,0,0,0,abc", "abc"},
      {"--bins 300", "300"},
      {"--grid 0", "grid"},
      {"--texture /nonexistent.png", "/nonexistent.png"},
      {"--scenario nope", "nope"},
      {"--camera 0,386,160,120", "px"},
      {"--window round", "round"},
      {"--image-size 320", "--image-size"},
  };
  for (const auto& [args, needle] : cases) {
    const Result r = run("servo --quiet --max-iterations 2 --out " + out + " " + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << args << ": " << r.output;
  }
}
