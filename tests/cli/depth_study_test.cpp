// histvs study depth: shards merge into exactly what an unsplit run writes,
// whatever the thread count, an interrupted run resumes, the figures are
// drawn, and bad options exit with 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "histvs/error.hpp"
#include "histvs_sim/studies/depth_study.hpp"
#include "shell_support.hpp"

namespace {

using histvs::test::shell;
using histvs::test::slurp;

std::filesystem::path fresh(const std::string& name) { return histvs::test::freshDir("depth-study-test", name); }

// 2 scenes x 1 draw x 2 features x 2 modes = 8 short runs.
const std::string kStudy = std::string(HISTVS_CLI) +
                           " study depth --quiet --relief-ratios 0.2 --object-ratios 0.2 --draws 1 --seed 2 "
                           "--max-translation 0.01 --max-rotation 2 --modes constant,exact --max-iterations 60";

}  // namespace

TEST(DepthStudy, ShardsMergeIntoExactlyTheUnsplitOutputWhateverTheThreads) {
  const auto whole = fresh("whole"), s1 = fresh("s1"), s2 = fresh("s2"), merged = fresh("merged");
  ASSERT_EQ(shell(kStudy + " --threads 2 --out " + whole.string() + " > /dev/null"), 0);
  ASSERT_EQ(shell(kStudy + " --no-plots --threads 1 --shard 1/2 --out " + s1.string() + " > /dev/null"), 0);
  ASSERT_EQ(shell(kStudy + " --no-plots --threads 2 --shard 2/2 --out " + s2.string() + " > /dev/null"), 0);
  ASSERT_EQ(shell(std::string(HISTVS_CLI) + " study merge --no-plots --out " + merged.string() + " " + s1.string() +
                  " " + s2.string() + " > /dev/null"),
            0);
  const std::string csv = slurp(whole / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 9);  // header + 8 runs
  EXPECT_EQ(slurp(merged / "results.csv"), csv);
  EXPECT_EQ(slurp(merged / "summary.json"), slurp(whole / "summary.json"));
  EXPECT_NE(csv.find(",scene,scene_kind,nonplanarity,feature,depth_mode"), std::string::npos);
  const nlohmann::json summary = nlohmann::json::parse(slurp(whole / "summary.json"));
  EXPECT_EQ(summary["study"], "depth");
  EXPECT_EQ(summary["methods"].size(), 4u);
  EXPECT_EQ(summary["by_scene"].size(), 2u);
  // Drawn by scripts/plot_study.py when matplotlib is there (scripts/setup installs it).
  if (std::filesystem::exists("/usr/bin/python3") && shell("/usr/bin/python3 -c 'import matplotlib' 2>/dev/null") == 0) {
    for (const char* f : {"rates.png", "final_errors.png", "iterations.png", "success_vs_nonplanarity.png"})
      EXPECT_TRUE(std::filesystem::exists(whole / f)) << f;
  }
}

TEST(DepthStudy, AnInterruptedRunResumesToTheSameResults) {
  const auto clean = fresh("clean"), cut = fresh("cut");
  ASSERT_EQ(shell(kStudy + " --no-plots --threads 1 --out " + clean.string() + " > /dev/null"), 0);
  shell("timeout -s TERM 2 " + kStudy + " --no-plots --threads 1 --out " + cut.string() + " > /dev/null 2>&1");
  const std::string log = slurp(cut / "runs.log");
  if (!log.empty()) {
    EXPECT_EQ(log.back(), '\n');  // only complete lines
  }
  ASSERT_EQ(shell(kStudy + " --no-plots --threads 1 --out " + cut.string() + " > /dev/null"), 0);
  EXPECT_EQ(slurp(cut / "results.csv"), slurp(clean / "results.csv"));
}

TEST(DepthStudy, OptionsRoundTripThroughJsonAndBadOnesAreRefused) {
  histvs::sim::DepthStudyOptions o;
  o.relief_ratios = {0, 0.25};
  o.modes = {histvs::DepthMode::desired};
  const histvs::sim::DepthStudyOptions back = histvs::sim::depthStudyOptionsFromJson(histvs::sim::toJson(o));
  EXPECT_EQ(histvs::sim::toJson(back), histvs::sim::toJson(o));
  EXPECT_EQ(histvs::sim::depthStudyRunCount(o), (2u + 4u) * 10u * 2u * 1u);
  // The occlusion families: 4 wall ratios x 2 textures, one slanted wall x 2, nothing x 2.
  o.families = {"wall", "slanted", "nothing"};
  EXPECT_EQ(histvs::sim::depthStudyRunCount(o), 12u * 10u * 2u * 1u);
  o.depth_edge_radius = 0;
  EXPECT_EQ(histvs::sim::toJson(histvs::sim::depthStudyOptionsFromJson(histvs::sim::toJson(o))),
            histvs::sim::toJson(o));
  o.families = {"sky"};
  EXPECT_THROW(o.validate(), histvs::InvalidArgument);
  o.families = {"relief"};
  o.relief_ratios = {1.5};
  EXPECT_THROW(o.validate(), histvs::InvalidArgument);
  EXPECT_EQ(shell(std::string(HISTVS_CLI) + " study depth --modes map --out /tmp/x 2>/dev/null"), 2);
  EXPECT_EQ(shell(std::string(HISTVS_CLI) + " study depth --draws 0 --out /tmp/x 2>/dev/null"), 2);
  EXPECT_EQ(shell(std::string(HISTVS_CLI) + " study depth --features sift --out /tmp/x 2>/dev/null"), 2);
}
