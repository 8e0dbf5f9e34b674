// Study folders through the program: a run that throws is a failed row and
// the study goes on (in the results, the resume and the merge), a full disk
// leaves a folder that resumes to the uninterrupted run's bytes, and
// scripts/test-study-crashes (SIGKILLs at random moments, two writers on one
// folder) runs as its own ctest with small counts (tests/CMakeLists.txt).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "shell_support.hpp"

namespace {

using histvs::test::shell;
using histvs::test::shellOutput;
using histvs::test::slurp;

std::filesystem::path fresh(const std::string& name) { return histvs::test::freshDir("study-crash-test", name); }

const std::string kStudy = std::string(HISTVS_CLI) +
                           " study compare --quiet --no-plots --scenario paper-4dof --draws 3 --seed 3 "
                           "--max-translation 0.01 --max-rotation 3 --methods photometric,bins-kernel "
                           "--max-iterations 30 --threads 2";

std::size_t lines(const std::string& s) { return static_cast<std::size_t>(std::count(s.begin(), s.end(), '\n')); }

}  // namespace

TEST(StudyCrash, RunsThatThrowAreFailedRowsWithTheirSentenceAndTheStudyGoesOn) {
  // Every run's renderer reads the default texture, here a file that is no
  // image: each run throws, after the study was validated and started.
  const auto images = fresh("images"), dir = fresh("failing"), s1 = fresh("s1"), s2 = fresh("s2"),
             merged = fresh("merged");
  std::filesystem::create_directories(images / "Klimt");
  std::ofstream(images / "Klimt" / "Klimt.pgm") << "not an image, at all";
  const std::string env = "VISP_INPUT_IMAGE_PATH=" + images.string() + " ";
  const auto r = shellOutput(env + kStudy + " --out " + dir.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("6 of 6 runs failed"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("run 5 (draw 2, method bins-kernel, condition nominal, scale 1) failed: Texture file"),
            std::string::npos)
      << r.output;
  const std::string csv = slurp(dir / "results.csv");
  ASSERT_EQ(lines(csv), 7u);
  EXPECT_NE(csv.find(",stop_reason,travel_m,reach_m,condition,scale,message\n"), std::string::npos) << csv;
  // The sentence, its commas as semicolons so the row keeps its columns.
  EXPECT_NE(csv.find(",,,,error,,,nominal,1,Texture file '"), std::string::npos) << csv;
  EXPECT_NE(csv.find("(PNG; JPEG; PGM/PPM/PBM"), std::string::npos) << csv;
  std::ifstream js(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(js);
  EXPECT_EQ(summary["methods"]["photometric"]["draws"], 3);
  EXPECT_EQ(summary["methods"]["photometric"]["success"], 0);
  // Finished runs, failed or not, are not done again; shards merge to the
  // same bytes, message column included.
  const auto again = shellOutput(env + kStudy + " --out " + dir.string());
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_EQ(again.output.find("failed:"), std::string::npos) << again.output;
  EXPECT_EQ(slurp(dir / "results.csv"), csv);
  ASSERT_EQ(shell(env + kStudy + " --shard 1/2 --out " + s1.string() + " > /dev/null 2>&1"), 0);
  ASSERT_EQ(shell(kStudy + " --shard 2/2 --out " + s2.string() + " > /dev/null"), 0);  // this shard's runs succeed
  ASSERT_EQ(shell(std::string(HISTVS_CLI) + " study merge --no-plots --out " + merged.string() + " " + s1.string() +
                  " " + s2.string() + " > /dev/null"),
            0);
  const std::string m = slurp(merged / "results.csv");
  EXPECT_NE(m.find(",message\n"), std::string::npos);
  EXPECT_NE(m.find(",nominal,1,\n"), std::string::npos) << m;  // the others' message is empty
}

TEST(StudyCrash, AFullDiskStopsTheStudyWithASentenceAndTheResumeGivesTheSameBytes) {
  const auto clean = fresh("clean"), dir = fresh("full");
  ASSERT_EQ(shell(kStudy + " --out " + clean.string() + " > /dev/null"), 0);
  // A file-size limit of 1 KiB: runs.log takes a few rows, then a write
  // fails (EFBIG, as ENOSPC would), and that row is taken back.
  const auto r = shellOutput("bash -c 'trap \"\" XFSZ; ulimit -f 1; exec \"$0\" \"$@\"' " + kStudy + " --out " +
                             dir.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("histvs: error: Cannot append to '" + (dir / "runs.log").string() + "': File too large."),
            std::string::npos)
      << r.output;
  const std::string log = slurp(dir / "runs.log");
  ASSERT_FALSE(log.empty());
  EXPECT_EQ(log.back(), '\n') << "a row cut short stayed in the log";
  const auto resumed = shellOutput(kStudy + " --out " + dir.string());
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_EQ(resumed.output.find("runs.log line"), std::string::npos) << resumed.output;
  EXPECT_EQ(slurp(dir / "results.csv"), slurp(clean / "results.csv"));
  EXPECT_EQ(slurp(dir / "summary.json"), slurp(clean / "summary.json"));
}

TEST(StudyCrash, ARealFullDiskToo) {
  // A 16 KiB tmpfs in a mount namespace of its own: needs root.
  if (::geteuid() != 0 || shell("unshare -m true 2>/dev/null") != 0) GTEST_SKIP() << "needs root and unshare -m";
  const auto clean = fresh("tmpfs-clean"), mnt = fresh("tmpfs"), copy = fresh("tmpfs-copy");
  std::filesystem::create_directories(mnt);
  ASSERT_EQ(shell(kStudy + " --out " + clean.string() + " > /dev/null"), 0);
  const auto r = shellOutput("unshare -m sh -c 'mount -t tmpfs -o size=16k tmpfs " + mnt.string() + " && " + kStudy +
                             " --out " + mnt.string() + "/s; echo exit $?; cp -r " + mnt.string() + "/s " +
                             copy.string() + "'");
  EXPECT_NE(r.output.find("No space left on device"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("exit 2"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("failure"), std::string::npos) << r.output;
  ASSERT_EQ(shell(kStudy + " --out " + copy.string() + " > /dev/null 2>&1"), 0);
  EXPECT_EQ(slurp(copy / "results.csv"), slurp(clean / "results.csv"));
}
