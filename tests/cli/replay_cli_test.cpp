// `histvs replay` on visp-images-data's Castle-simu sequence and cube.mpeg
// video (docs/replay.md): one command each, its report, and bad input as
// exit code 2 with a sentence.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>
#include <nlohmann/json.hpp>

#include "shell_support.hpp"
#include "visp_images.hpp"

using namespace histvs;
namespace fs = std::filesystem;
using histvs::test::kCastle;
using histvs::test::kCube;

TEST(Replay, CastleSimuAgainstItsLastFrameFromOneCommand) {
  if (!fs::exists(kCastle)) GTEST_SKIP() << kCastle << " is not installed (visp-images-data)";
  const fs::path out = test::freshDir("replay", "castle");
  const std::string cmd = std::string(HISTVS_CLI) + " replay --images " + kCastle + "/Images/Image_%04d.pgm" +
                          " --depth-maps " + kCastle + "/Depth/Depth_%04d.bin --depth-extrinsics 0.05,0,0,0,0,0" +
                          " --poses " + kCastle + "/CameraPose/Camera_%03d.txt --camera 700,700,320,240" +
                          " --desired-frame last --quiet --no-plots --out " + out.string();
  const test::ShellResult r = test::shellOutput(cmd);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("median angle to the goal"), std::string::npos) << r.output;
  const nlohmann::json j = nlohmann::json::parse(test::slurp(out / "replay.json"));
  EXPECT_EQ(j["frames"], 40);
  EXPECT_EQ(j["desired"]["source"], kCastle + "/Images/Image_0040.pgm");
  EXPECT_EQ(j["constant_z_from"], "the median of the desired depth map");
  // Every frame but the last, which is the goal, has an angle to it.
  EXPECT_EQ(j["goal_angle"]["frames"], 39);
  // docs/replay.md: 42.6 deg, all 39 below 90 deg, with the default method.
  const double median = j["goal_angle"]["median_deg"].get<double>();
  EXPECT_GT(median, 20.0);
  EXPECT_LT(median, 60.0);
  EXPECT_GE(j["goal_angle"]["below_90_deg"].get<int>(), 35);
  EXPECT_GT(j["predicted_change"]["correlation"].get<double>(), 0.9);
  const std::string csv = test::slurp(out / "replay.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 41);
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "desired.png"));
}

TEST(Replay, CubeVideoAgainstItsLastFrame) {
  if (!fs::exists(kCube)) GTEST_SKIP() << kCube << " is not installed (visp-images-data)";
  const fs::path out = test::freshDir("replay", "cube");
  const std::string cmd = std::string(HISTVS_CLI) + " replay --video " + kCube +
                          " --camera 600,600,320,240 --z 1 --desired-frame last --quiet --no-plots --out " +
                          out.string();
  const test::ShellResult r = test::shellOutput(cmd);
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(test::slurp(out / "replay.json"));
  const int frames = j["frames"].get<int>();
  EXPECT_GT(frames, 10);
  EXPECT_EQ(j["sequence"]["frames"], frames);
  EXPECT_EQ(j["goal_angle"]["frames"], 0);  // no poses
  EXPECT_TRUE(j["goal_angle"]["median_deg"].is_null());
  const std::string csv = test::slurp(out / "replay.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), frames + 1);
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  // Bad input is exit code 2 with a sentence naming it.
  const test::ShellResult no_camera =
      test::shellOutput(std::string(HISTVS_CLI) + " replay --video " + kCube + " --desired-frame last --out " + out.string());
  EXPECT_EQ(no_camera.code, 2);
  EXPECT_NE(no_camera.output.find("--camera px,py,u0,v0"), std::string::npos) << no_camera.output;
  const test::ShellResult no_z = test::shellOutput(std::string(HISTVS_CLI) + " replay --video " + kCube +
                                                   " --camera 600,600,320,240 --desired-frame last --out " + out.string());
  EXPECT_EQ(no_z.code, 2);
  EXPECT_NE(no_z.output.find("--z Z"), std::string::npos) << no_z.output;
  const test::ShellResult past = test::shellOutput(std::string(HISTVS_CLI) + " replay --video " + kCube +
                                                   " --camera 600,600,320,240 --z 1 --desired-frame 100000 --out " +
                                                   out.string());
  EXPECT_EQ(past.code, 2);
  EXPECT_NE(past.output.find("100000"), std::string::npos) << past.output;
}

namespace {

// |(vx, vy, vz)| of each row of a replay.csv, in order.
std::vector<double> commandedTranslations(const std::string& csv) {
  std::vector<double> out;
  std::istringstream lines(csv);
  std::string line;
  std::getline(lines, line);  // the header: vx, vy, vz are fields 7 to 9
  while (std::getline(lines, line)) {
    std::vector<std::string> f;
    std::istringstream cells(line);
    for (std::string c; std::getline(cells, c, ',');) f.push_back(c);
    out.push_back(Eigen::Vector3d(std::stod(f.at(7)), std::stod(f.at(8)), std::stod(f.at(9))).norm());
  }
  return out;
}

}  // namespace

TEST(Replay, AWorkspaceRadiusHoldsTheServosCommandsInsideIt) {
  if (!fs::exists(kCastle)) GTEST_SKIP() << kCastle << " is not installed (visp-images-data)";
  const fs::path out = test::freshDir("replay", "castle-workspace");
  const std::string base = std::string(HISTVS_CLI) + " replay --images " + kCastle + "/Images/Image_%04d.pgm" +
                           " --camera 700,700,320,240 --z 0.6 --desired-frame last --stop-at-final --quiet --no-plots";
  // 1 mm: the servo's first command already leaves it (0.25 Z per period).
  const test::ShellResult r = test::shellOutput(base + " --workspace-radius 0.001 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  const test::ShellResult free = test::shellOutput(base + " --out " + (out / "free").string());
  ASSERT_EQ(free.code, 0) << free.output;
  const nlohmann::json j = nlohmann::json::parse(test::slurp(out / "replay.json"));
  EXPECT_EQ(j["stop"]["workspace_radius_m"], 0.001);
  // 40 frames: held, the servo runs on (a stage is held 60 before it hands over).
  EXPECT_EQ(j["statuses"]["running"], 40) << j["statuses"].dump();
  const std::vector<double> held = commandedTranslations(test::slurp(out / "replay.csv"));
  const std::vector<double> asked = commandedTranslations(test::slurp(out / "free" / "replay.csv"));
  ASSERT_EQ(held.size(), 40u);
  ASSERT_EQ(asked.size(), 40u);
  // The first command ends on the sphere, 1 mm in one 0.04 s period (the
  // rotation sent with it bends the centre's path by a few percent); the
  // free servo's goes past it, and its 40 commands add up to far more.
  EXPECT_NEAR(held[0] * 0.04, 0.001, 1e-4);
  EXPECT_GT(asked[0] * 0.04, 0.002);
  double held_path = 0, asked_path = 0;
  for (std::size_t k = 0; k < held.size(); ++k) {
    held_path += held[k] * 0.04;
    asked_path += asked[k] * 0.04;
  }
  EXPECT_LT(held_path, 0.5 * asked_path);
  const test::ShellResult bad = test::shellOutput(base + " --workspace-radius -1 --out " + (out / "bad").string());
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("workspace_radius"), std::string::npos) << bad.output;
}
