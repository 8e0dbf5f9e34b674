// Studies on the user's scene (scene_overrides.hpp): study compare and study
// depth take --texture, --scene, the camera and the image size, record them
// in study.json, and shard and merge as before; a study with no --methods
// runs the methods that fit its camera; a study on the presets describes
// itself as it always did.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "histvs_sim/render/texture.hpp"
#include "histvs_sim/studies/compare_study.hpp"
#include "histvs_sim/studies/depth_study.hpp"
#include "shell_support.hpp"

using namespace histvs;
using test::shell;
using test::shellOutput;
using test::slurp;

namespace {

namespace fs = std::filesystem;

fs::path fresh(const std::string& name) { return test::freshDir("study-scene", name); }

// A texture of the user's: the procedural one at another seed, as a PNG,
// one file per test: ctest runs the tests of this file side by side, and one
// rewriting a file another's study is reading made that study's rows differ.
std::string userTexture(const std::string& test) {
  const fs::path p = fs::temp_directory_path() / ("histvs-study-scene-" + test + "-texture.png");
  cv::imwrite(p.string(), sim::proceduralTexture(480, 360, 11));
  return p.string();
}

const std::string kCompare = std::string(HISTVS_CLI) +
                             " study compare --quiet --no-plots --scenario paper-4dof --draws 4 --seed 5 "
                             "--max-translation 0.01 --max-rotation 2 --methods photometric,kernel-photometric "
                             "--max-iterations 40";

nlohmann::json studyJson(const fs::path& dir) { return nlohmann::json::parse(slurp(dir / "study.json")); }

}  // namespace

TEST(StudyScene, CompareRunsOnTheUsersTextureAndCameraAndShardsMergeExactly) {
  const std::string texture = userTexture("compare");
  const std::string options = " --texture " + texture + " --camera 400,400,80,60 --image-size 160x120";
  const fs::path whole = fresh("whole"), s1 = fresh("s1"), s2 = fresh("s2"), merged = fresh("merged"),
                 preset = fresh("preset");
  ASSERT_EQ(shell(kCompare + options + " --out " + whole.string()), 0);
  const nlohmann::json j = studyJson(whole);
  EXPECT_EQ(j["texture"], fs::absolute(texture).lexically_normal().string());
  EXPECT_EQ(j["camera"], nlohmann::json({400.0, 400.0, 80.0, 60.0}));
  EXPECT_EQ(j["image_size"], nlohmann::json({160, 120}));
  ASSERT_EQ(shell(kCompare + options + " --threads 1 --shard 1/2 --out " + s1.string()), 0);
  ASSERT_EQ(shell(kCompare + options + " --shard 2/2 --out " + s2.string()), 0);
  ASSERT_EQ(shell(std::string(HISTVS_CLI) + " study merge --no-plots --out " + merged.string() + " " + s1.string() +
                  " " + s2.string()),
            0);
  EXPECT_EQ(slurp(merged / "results.csv"), slurp(whole / "results.csv"));
  EXPECT_EQ(slurp(merged / "summary.json"), slurp(whole / "summary.json"));
  // The texture and camera were used: the same draws on the preset end elsewhere.
  ASSERT_EQ(shell(kCompare + " --out " + preset.string()), 0);
  EXPECT_NE(slurp(preset / "results.csv"), slurp(whole / "results.csv"));
  // A rerun with another texture is another study.
  const test::ShellResult other = shellOutput(kCompare + " --out " + whole.string());
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.output.find("describes a different study"), std::string::npos) << other.output;
}

TEST(StudyScene, ComparePresetStudiesDescribeThemselvesAsTheyAlwaysDid) {
  sim::CompareOptions o;
  o.methods = {"photometric"};
  const nlohmann::json j = sim::toJson(o);
  for (const char* key : {"texture", "scene", "distance_m", "plane_size_m", "camera", "image_size"})
    EXPECT_FALSE(j.contains(key)) << key;
  const sim::CompareOptions back = sim::compareOptionsFromJson(j);
  EXPECT_TRUE(back.overrides.empty());
  EXPECT_EQ(sim::toJson(back), j);
}

TEST(StudyScene, CompareRunsOnTheUsersRaycastSceneAndDepthStudiesTooFromOneFile) {
  const std::string scene = std::string(HISTVS_SOURCE_DIR) + "/sim/scenes/relief.yaml";
  const fs::path c = fresh("scene-compare"), d = fresh("scene-depth");
  ASSERT_EQ(shell(std::string(HISTVS_CLI) + " study compare --quiet --no-plots --scene " + scene +
                  " --distance 0.8 --draws 1 --methods kernel-photometric --max-iterations 10 --out " + c.string()),
            0);
  EXPECT_EQ(studyJson(c)["scene"], scene);
  EXPECT_EQ(studyJson(c)["distance_m"], 0.8);
  EXPECT_NE(slurp(c / "results.csv").find("kernel-photometric"), std::string::npos);
  ASSERT_EQ(shell(std::string(HISTVS_CLI) + " study depth --quiet --no-plots --scene " + scene +
                  " --draws 1 --modes constant,exact --features histogram --max-iterations 10 --out " + d.string()),
            0);
  const std::vector<sim::StudyRow> rows = sim::readRows((d / "results.csv").string());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(sim::field(rows[0], "scene"), "relief");
  EXPECT_EQ(sim::field(rows[0], "scene_kind"), "file");
  // The relief's +-4 cm seen from 0.8 m: a depth range of about 0.1 Z.
  EXPECT_NEAR(std::stod(sim::field(rows[0], "nonplanarity")), 0.1, 0.02);
  EXPECT_EQ(studyJson(d)["scene"], scene);
}

TEST(StudyScene, DepthStudiesRetextureTheirOwnScenes) {
  const std::string texture = userTexture("depth");
  const std::string study = std::string(HISTVS_CLI) +
                            " study depth --quiet --no-plots --families relief --relief-ratios 0.1 --draws 1 "
                            "--modes constant --features histogram --max-iterations 10";
  const fs::path own = fresh("depth-own"), users = fresh("depth-users");
  ASSERT_EQ(shell(study + " --out " + own.string()), 0);
  ASSERT_EQ(shell(study + " --texture " + texture + " --out " + users.string()), 0);
  EXPECT_EQ(studyJson(users)["texture"], texture);
  const sim::StudyRow a = sim::readRows((own / "results.csv").string()).at(0),
                      b = sim::readRows((users / "results.csv").string()).at(0);
  EXPECT_EQ(sim::field(a, "tx_m"), sim::field(b, "tx_m"));  // the same draw
  EXPECT_NE(sim::field(a, "final_translation_m"), sim::field(b, "final_translation_m"));
}

TEST(StudyScene, ANamedMethodThatDoesNotFitTheCameraAndBadScenesAreRefused) {
  const fs::path out = fresh("refused");
  auto refused = [&](const std::string& args, const std::string& part) {
    const test::ShellResult r = shellOutput(std::string(HISTVS_CLI) + " study compare --quiet --no-plots --draws 1 " +
                                            args + " --out " + out.string());
    EXPECT_EQ(r.code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(part), std::string::npos) << args << "\n" << r.output;
  };
  refused("--methods chromaticity-zncc", "add --colour");
  refused("--texture /nonexistent/t.png", "/nonexistent/t.png");
  refused("--texture " + userTexture("refused") + " --scene " + std::string(HISTVS_SOURCE_DIR) +
              "/sim/scenes/relief.yaml",
          "--texture shapes the planar scene");
  refused("--scenario paper-nonplanar --texture " + userTexture("refused"), "is ray-cast");
  refused("--image-size 0x10", "--image-size");
  refused("--camera 0,1,2,3", "px");
  EXPECT_FALSE(fs::exists(out / "study.json"));
}

TEST(StudyScene, WithNoMethodsACompareStudyRunsThoseThatFitItsCamera) {
  const std::vector<std::string> grey = sim::defaultMethods(false), colour = sim::defaultMethods(true);
  EXPECT_EQ(colour, methodNames());
  EXPECT_LT(grey.size(), colour.size());
  for (const std::string& m : grey) EXPECT_FALSE(needsColour(method(m))) << m;
  for (const std::string& m : colour)
    if (std::find(grey.begin(), grey.end(), m) == grey.end()) {
      EXPECT_TRUE(needsColour(method(m))) << m;
    }
  // The grey default runs to its end (it used to stop at the first colour method).
  const fs::path out = fresh("default-methods");
  const test::ShellResult r =
      shellOutput(std::string(HISTVS_CLI) +
                  " study compare --quiet --no-plots --scenario paper-4dof --draws 1 --max-iterations 2 --out " +
                  out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(studyJson(out)["methods"].get<std::vector<std::string>>(), grey);
  EXPECT_EQ(sim::readRows((out / "results.csv").string()).size(), grey.size());
}

TEST(StudyScene, SlurmSubmissionCarriesTheSceneOptionsToEveryTask) {
  const fs::path out = fresh("submit");
  const test::ShellResult r =
      shellOutput(std::string(HISTVS_CLI) + " study submit compare --scenario paper-4dof --texture " +
                  userTexture("submit") + " --draws 4 --methods photometric --shards 2 --dry-run --out " +
                  out.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("--texture " + userTexture("submit")), std::string::npos) << r.output;
}
