// Studies: the same rows whatever the thread count and the shard split, and
// an interrupted run that resumes to exactly what an uninterrupted one writes.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "histvs_sim/studies/compare_study.hpp"
#include "shell_support.hpp"

namespace {

using histvs::test::shell;
using histvs::test::slurp;

std::filesystem::path fresh(const std::string& name) { return histvs::test::freshDir("study-test", name); }

const std::string kStudy = std::string(HISTVS_CLI) +
                           " study compare --quiet --scenario paper-4dof --draws 6 --seed 3 --max-translation 0.01 "
                           "--max-rotation 3 --methods photometric,bins-kernel --max-iterations 40 --no-plots";

}  // namespace

TEST(Study, DrawsAreDeterministicAndInsideTheirBounds) {
  for (int i = 0; i < 200; ++i) {
    const histvs::Vector6d a = histvs::sim::drawOffset(7, i, 0.05, 5), b = histvs::sim::drawOffset(7, i, 0.05, 5);
    EXPECT_EQ(a, b);
    EXPECT_LE(a.head<3>().norm(), 0.05);
    EXPECT_LE(a.tail<3>().norm(), 5 * M_PI / 180 + 1e-12);
  }
  EXPECT_NE(histvs::sim::drawOffset(7, 0, 0.05, 5), histvs::sim::drawOffset(8, 0, 0.05, 5));
}

TEST(Study, ShardsMergeIntoExactlyTheUnsplitOutputWhateverTheThreads) {
  const auto whole = fresh("whole"), s1 = fresh("s1"), s2 = fresh("s2"), merged = fresh("merged");
  ASSERT_EQ(shell(kStudy + " --threads 2 --out " + whole.string()), 0);
  ASSERT_EQ(shell(kStudy + " --threads 1 --shard 1/2 --out " + s1.string()), 0);
  ASSERT_EQ(shell(kStudy + " --threads 2 --shard 2/2 --out " + s2.string()), 0);
  ASSERT_EQ(shell(std::string(HISTVS_CLI) + " study merge --no-plots --out " + merged.string() + " " + s1.string() + " " +
                  s2.string() + " > /dev/null"),
            0);
  const std::string csv = slurp(whole / "results.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 13);  // header + 6 draws x 2 methods
  EXPECT_EQ(slurp(merged / "results.csv"), csv);
  EXPECT_EQ(slurp(merged / "summary.json"), slurp(whole / "summary.json"));
}

TEST(Study, AnInterruptedRunResumesWithoutRedoingFinishedRuns) {
  const auto clean = fresh("clean"), cut = fresh("cut");
  ASSERT_EQ(shell(kStudy + " --threads 1 --out " + clean.string()), 0);
  // Interrupt the same study early, then run it again to completion.
  shell("timeout -s INT 1.5 " + kStudy + " --threads 1 --out " + cut.string());
  const std::string log = slurp(cut / "runs.log");
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log.back(), '\n');  // only complete lines
  const auto lines_before = std::count(log.begin(), log.end(), '\n');
  std::FILE* p = popen((kStudy + " --threads 1 --out " + cut.string() + " 2>&1").c_str(), "r");
  std::array<char, 4096> buf;
  std::string out;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  ASSERT_EQ(pclose(p), 0) << out;
  EXPECT_EQ(slurp(cut / "results.csv"), slurp(clean / "results.csv"));
  EXPECT_EQ(slurp(cut / "summary.json"), slurp(clean / "summary.json"));
  // The rerun appended only the runs the first attempt had not finished.
  const std::string log_after = slurp(cut / "runs.log");
  EXPECT_EQ(std::count(log_after.begin(), log_after.end(), '\n'), 13);
  EXPECT_GE(lines_before, 1);
}

TEST(Study, BadArgumentsExitWithTwo) {
  EXPECT_EQ(shell(std::string(HISTVS_CLI) + " study compare --draws 0 --out /tmp/x 2>/dev/null"), 2);
  EXPECT_EQ(shell(std::string(HISTVS_CLI) + " study compare --methods nope --out /tmp/x 2>/dev/null"), 2);
  EXPECT_EQ(shell(std::string(HISTVS_CLI) + " study compare --shard 3/2 --out /tmp/x 2>/dev/null"), 2);
}

TEST(Study, ObjectFrameOffsetsRotateAboutTheObjectOrigin) {
  histvs::Vector6d draw;
  draw << 0.01, -0.02, 0.03, 0.05, -0.02, 0.08;
  EXPECT_EQ(histvs::sim::initialOffset(draw, "camera", 1.0), draw);
  // c*Mc from an object-frame draw: the initial cMo is the desired one with
  // the draw's translation added and the draw's rotation.
  const histvs::Vector6d init = histvs::sim::initialOffset(draw, "object", 1.0);
  histvs::Vector6d desired;
  desired << 0, 0, 1.0, 0, 0, 0;
  const histvs::Pose cMo = histvs::poseFromVector(init).inverse() * histvs::poseFromVector(desired);
  EXPECT_TRUE(cMo.translation().isApprox(Eigen::Vector3d(0.01, -0.02, 1.03), 1e-12));
  EXPECT_TRUE(cMo.linear().isApprox(histvs::poseFromVector(draw).linear(), 1e-12));
  // The plane's centre stays near the optical axis; about the camera centre it swings away.
  EXPECT_LT(cMo.translation().head<2>().norm(), 0.03);
}

// A method file runs beside the named methods under its file's stem; the
// same method as a named one gives that one's rows, and study.json keeps
// the method itself, so a resumed study with an edited file is refused.
TEST(Study, MethodFilesRunUnderTheirStemAndAreKeptInStudyJson) {
  const auto dir = fresh("method-file"), out = fresh("method-file-out");
  std::filesystem::create_directories(dir);
  const std::string cli = HISTVS_CLI;
  ASSERT_EQ(shell(cli + " servo --method bins-kernel --dry-run > " + (dir / "tuned.json").string()), 0);
  const std::string study = kStudy + " --threads 2 --method-file " + (dir / "tuned.json").string();
  ASSERT_EQ(shell(study + " --out " + out.string() + " > /dev/null"), 0);
  const std::vector<histvs::sim::StudyRow> rows = histvs::sim::readRows((out / "results.csv").string());
  ASSERT_EQ(rows.size(), 18u);  // 6 draws x (2 named + 1 file)
  for (std::size_t i = 0; i < rows.size(); i += 3) {
    EXPECT_EQ(histvs::sim::field(rows[i + 1], "method"), "bins-kernel");
    EXPECT_EQ(histvs::sim::field(rows[i + 2], "method"), "tuned");
    for (const char* column : {"final_translation_m", "final_rotation_deg", "iterations", "stop_reason"})
      EXPECT_EQ(histvs::sim::field(rows[i + 2], column), histvs::sim::field(rows[i + 1], column)) << column;
  }
  const std::string spec = slurp(out / "study.json");
  EXPECT_NE(spec.find("\"custom_methods\""), std::string::npos);
  // The file edited (the gain), the same folder: a different study.
  std::string text = slurp(dir / "tuned.json");
  const std::size_t at = text.find("\"lambda\"");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find(',', at) - at, "\"lambda\": 0.5");
  std::ofstream(dir / "tuned.json") << text;
  const auto refused = histvs::test::shellOutput(study + " --out " + out.string());
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.output.find("custom_methods"), std::string::npos) << refused.output;
  // A file whose stem a named method has, and a missing file, are sentences.
  ASSERT_EQ(shell("cp " + (dir / "tuned.json").string() + " " + (dir / "photometric.json").string()), 0);
  const auto clash = histvs::test::shellOutput(kStudy + " --method-file " + (dir / "photometric.json").string() +
                                               " --out " + fresh("clash").string());
  EXPECT_EQ(clash.code, 2);
  EXPECT_NE(clash.output.find("named 'photometric'"), std::string::npos) << clash.output;
  const auto missing = histvs::test::shellOutput(kStudy + " --method-file " + (dir / "none.json").string() +
                                                 " --out " + fresh("missing").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.output.find("none.json"), std::string::npos) << missing.output;
}
