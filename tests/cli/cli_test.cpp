// The histvs program: exit 0 on a converged run with its report written,
// exit 2 with a message on bad input.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "histvs/method.hpp"
#include <opencv2/imgcodecs.hpp>
#include <vector>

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
  for (const char* k : {"scenario", "method", "stop", "loop", "servo", "success", "termination", "message",
                        "iterations", "switch_iterations", "initial_translation_error_m", "initial_rotation_error_deg",
                        "final_translation_error_m", "final_rotation_error_deg", "mean_step_ms", "wall_time_s"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["scenario"], "paper-4dof");
  EXPECT_EQ(j["method"]["name"], histvs::kDefaultMethod);
  EXPECT_EQ(j["method"]["stages"].size(), 2u);
  EXPECT_TRUE(j["success"].get<bool>());
  EXPECT_FALSE(j["message"].get<std::string>().empty());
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
      {"--depth map", "map"},
      {"--scene /nonexistent.yaml", "/nonexistent.yaml"},
      {"--scenario paper-nonplanar --texture /tmp/t.png", "--texture"},
      {"--control lm", "levenberg-marquardt"},
      {"--method photometric --bins 8", "--bins"},
      {"--method nope", "kernel-photometric"},
      {"--feature photometric --coarse-sigma 2", "--coarse-sigma"},
      {"--lost-untextured 2", "lost_untextured"},
      {"--method orientation-zncc --orientation-bins 3", "3"},
      {"--method kernel-photometric --orientation-grid 4x3", "--orientation-grid"},
      {"--method normalized-zncc --zncc-tiles 40", "40"},
      {"--method mi --mi-bins 1", "1"},
      {"--colour-space rgb", "--colour-space sets the colour stages"},
      {"--colour --method chromaticity-zncc --colour-space lab", "rg-chromaticity"},
      {"--method chromaticity-zncc", "Frame::colour"},
      {"--combine histogram", "two or more features, got 1"},
      {"--method kernel-photometric --weighting desired-trace", "--weighting sets the combined stages"},
      {"--delay -1", "delay"},
      {"--delay 40", "delay"},
      {"--max-velocity 0.2", "--max-velocity"},
      {"--max-velocity 0.2,0", "positive"},
      {"--max-acceleration 1,2,3", "--max-acceleration"},
      {"--actuation-noise 2", "actuation noise"},
      {"--period-jitter 1", "period jitter"},
      {"--servo-delay 1 --compensate-delay", "give one"},
      {"--focal-error 0.7", "focal"},
      {"--principal-point-error 5", "--principal-point-error"},
      {"--depth-error -1", "depth error"},
      {"--oscillation-window 3", "window"},
      {"--max-gain-reductions 99", "max_reductions"},
  };
  for (const auto& [args, needle] : cases) {
    const Result r = run("servo --quiet --max-iterations 2 --out " + out + " " + args);
    EXPECT_EQ(r.code, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << args << ": " << r.output;
  }
}

TEST(Cli, TheRobotsLoopFromTheCommandLine) {
  // A frame late with ViSP's limits, told its delay, the servo converges and
  // the report records the robot and what the servo was told.
  const std::string out = tempDir("robot");
  const Result r = run("servo --scenario paper-4dof --quiet --delay 1 --max-velocity visp --compensate-delay "
                       "--max-acceleration 2,5 --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream js(std::filesystem::path(out) / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j["robot"]["delay_frames"], 1.0);
  EXPECT_EQ(j["robot"]["servo_delay_frames"], 1.0);
  EXPECT_EQ(j["robot"]["limits"]["velocity"][0], 0.2);
  EXPECT_EQ(j["robot"]["limits"]["acceleration"][5], 5.0);
  EXPECT_EQ(j["servo"]["robot"]["delay_frames"], 1.0);
  EXPECT_EQ(j["servo"]["robot"]["limits"]["velocity"][3], 0.7);
  EXPECT_GT(j["travel_m"].get<double>(), 0.0);
  // The dry run resolves the same set-up.
  const Result d = run("servo --scenario paper-4dof --dry-run --delay 2 --max-velocity 0.1,0.5");
  ASSERT_EQ(d.code, 0) << d.output;
  const nlohmann::json dj = nlohmann::json::parse(d.output);
  EXPECT_EQ(dj["robot"]["delay_frames"], 2.0);
  EXPECT_EQ(dj["robot"]["servo_delay_frames"], 0.0);
  EXPECT_EQ(dj["robot"]["limits"]["velocity"][2], 0.1);
}

TEST(Cli, ColourScenesAndColourStagesFromTheCommandLine) {
  const std::string out = tempDir("colour");
  Result r = run("servo --colour --method chromaticity-zncc --colour-space hue-saturation --bins 8 "
                 "--combine colour,orientation --weighting none --dry-run");
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_TRUE(j["scene"]["colour"].get<bool>());
  const nlohmann::json& stage = j["method"]["stages"][0];
  EXPECT_EQ(stage["kind"], "combined");
  EXPECT_EQ(stage["weighting"], "none");
  EXPECT_EQ(stage["features"][0]["space"], "hue-saturation");
  EXPECT_EQ(stage["features"][0]["bins"], 8);
  EXPECT_EQ(stage["features"][1]["kind"], "orientation");
  r = run("servo --scenario paper-4dof --colour --method colour-photometric --quiet --out " + out);
  EXPECT_EQ(r.code, 0) << r.output;
}

TEST(Cli, PaperNonplanarConvergesFromTheCommandLine) {
  const std::string out = tempDir("nonplanar");
  const Result r = run("servo --scenario paper-nonplanar --quiet --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream js(std::filesystem::path(out) / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_LT(j["final_translation_error_m"].get<double>(), 1e-3);
  EXPECT_LT(j["final_rotation_error_deg"].get<double>(), 0.1);
  EXPECT_TRUE(j["scene"].contains("raycast"));
}

TEST(Cli, RenderWritesImageDepthAndMask) {
  const std::string out = tempDir("render");
  const std::string scene = std::string(HISTVS_SOURCE_DIR) + "/sim/scenes/plane-with-objects.yaml";
  const Result r = run("render --scene " + scene + " --pose 0.01,0,0.7,5,-5,10 --image-size 161x121 "
                       "--camera 200,200,80,60 --out " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  const std::filesystem::path d(out);
  const cv::Mat image = cv::imread((d / "image.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat mm = cv::imread((d / "depth_mm.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat colour = cv::imread((d / "depth_colour.png").string(), cv::IMREAD_UNCHANGED);
  const cv::Mat ids = cv::imread((d / "object_id.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(image.type(), CV_8UC1);
  EXPECT_EQ(image.size(), cv::Size(161, 121));
  ASSERT_EQ(mm.type(), CV_16UC1);
  EXPECT_EQ(colour.type(), CV_8UC3);
  ASSERT_EQ(ids.type(), CV_16UC1);
  // The PFM holds the same depth as the millimetre PNG, bottom row first.
  std::ifstream pfm(d / "depth.pfm", std::ios::binary);
  std::string magic;
  int w = 0, h = 0;
  double scale = 0;
  pfm >> magic >> w >> h >> scale;
  pfm.get();
  ASSERT_EQ(magic, "Pf");
  ASSERT_EQ(w, 161);
  ASSERT_EQ(h, 121);
  EXPECT_LT(scale, 0);  // little-endian
  std::vector<float> z(static_cast<std::size_t>(w) * h);
  pfm.read(reinterpret_cast<char*>(z.data()), static_cast<std::streamsize>(z.size() * sizeof(float)));
  ASSERT_TRUE(pfm);
  int objects = 0;
  float box_nearest = 1e9f;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float zf = z[static_cast<std::size_t>(h - 1 - v) * w + u];
      EXPECT_NEAR(mm.at<std::uint16_t>(v, u), zf * 1000.0, 0.5 + 1e-3 * zf * 1000.0);
      if (ids.at<std::uint16_t>(v, u) > 1) ++objects;
      if (ids.at<std::uint16_t>(v, u) == 2) box_nearest = std::min(box_nearest, zf);
    }
  EXPECT_GT(objects, 100);
  EXPECT_LT(box_nearest, 0.62f);  // the top of the 12 cm box, nearer than the plane
  EXPECT_EQ(run("render --scene " + scene + " --pose 0,0,0.7 --out " + out).code, 2);
  EXPECT_EQ(run("render --scene " + scene + " --supersampling 0 --out " + out).code, 2);
  EXPECT_EQ(run("render --scene /nonexistent.yaml --out " + out).code, 2);
}

TEST(Cli, ServoTakesAMeasuredDesiredDepthMapAndRefusesABadOne) {
  // A scene before nothing, and the desired view's depth as a 16-bit
  // millimetre PNG (0 where nothing is hit: a sensor's holes), rendered.
  const std::string out = tempDir("desired-depth");
  const std::string scene = std::string(HISTVS_SOURCE_DIR) + "/sim/scenes/box-before-nothing.yaml";
  ASSERT_EQ(run("render --scene " + scene + " --pose 0,0,0.5,0,0,0 --out " + out + "/render").code, 0);
  const std::string depth = out + "/render/depth_mm.png";
  const Result r = run("servo --scene " + scene + " --distance 0.5 --depth desired --desired-depth " + depth +
                       " --init 0.005,0,0,0,0,0.5 --max-iterations 5 --quiet --out " + out + "/servo");
  // It runs its 5 iterations (exit 0 or 1 by where they end; 2 would be bad input).
  EXPECT_TRUE(r.code == 0 || r.code == 1) << r.output;
  EXPECT_NE(r.output.find("after 5 iterations"), std::string::npos) << r.output;
  const Result bad = run("servo --scene " + scene + " --distance 0.5 --depth desired --desired-depth " + depth +
                         " --image-size 160x120 --camera 193,193,80,60 --quiet --out " + out + "/bad");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.output.find("but the images are 160 x 120"), std::string::npos) << bad.output;
}
