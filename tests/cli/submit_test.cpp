// histvs study submit | status without a cluster: the parsers of Slurm's
// output, bad input (exit 2 and a sentence), and a whole submission driven by
// stand-in sbatch, squeue and sacct programs, its tasks run by hand, merging
// into exactly what an unsplit run writes. scripts/test-slurm does the same
// on a real Slurm.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "histvs/error.hpp"
#include "shell_support.hpp"
#include "submit_command.hpp"

namespace {

namespace fs = std::filesystem;
using histvs::test::shell;
using histvs::test::shellOutput;
using histvs::test::slurp;

fs::path fresh(const std::string& name) { return histvs::test::freshDir("submit-test", name); }

// 2 draws x 2 methods = 4 short runs.
const std::string kStudyOptions =
    "--quiet --scenario paper-4dof --draws 2 --seed 5 --max-translation 0.01 --max-rotation 3 "
    "--methods photometric,bins-kernel --max-iterations 30 --no-plots";
const std::string kHistvs = HISTVS_CLI;

void writeProgram(const fs::path& p, const std::string& body) {
  std::ofstream(p) << "#!/bin/sh\n" << body;
  fs::permissions(p, fs::perms::owner_all);
}

// A folder of stand-ins for the Slurm clients: sbatch logs its arguments and
// prints job ids from 100 up, squeue prints the file squeue.txt, sacct fails
// as it does on a cluster without accounting.
fs::path fakeSlurm(const fs::path& dir) {
  fs::create_directories(dir);
  std::ofstream(dir / "next_id") << "100\n";
  std::ofstream(dir / "squeue.txt");
  writeProgram(dir / "sbatch", "echo \"$*\" >> '" + (dir / "sbatch.log").string() + "'\nn=$(cat '" +
                                   (dir / "next_id").string() + "')\necho $((n + 1)) > '" + (dir / "next_id").string() +
                                   "'\necho \"$n\"\n");
  writeProgram(dir / "squeue", "cat '" + (dir / "squeue.txt").string() + "'\n");
  writeProgram(dir / "sacct", "echo 'Slurm accounting storage is disabled' >&2\nexit 1\n");
  return dir;
}

std::string withPath(const fs::path& bin, const std::string& cmd) {
  return "PATH='" + bin.string() + ":/usr/bin:/bin' " + cmd;
}

}  // namespace

TEST(Submit, ParsesTaskListsAndSlurmStates) {
  EXPECT_EQ(histvs::cli::parseTaskList("1-3,7"), (std::vector<int>{1, 2, 3, 7}));
  EXPECT_EQ(histvs::cli::parseTaskList("[4,2-3%2]"), (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(histvs::cli::formatTaskList({1, 2, 3, 5, 7, 8}), "1-3,5,7-8");
  for (const char* bad : {"", "3-1", "a", "1-", "-2", "1,,2"})
    EXPECT_THROW(histvs::cli::parseTaskList(bad), histvs::InvalidArgument) << bad;

  // squeue --noheader --array --states=all --format=%i|%T
  const auto q = histvs::cli::parseJobStates("12_1|COMPLETED\n12_2|RUNNING\n12_3|PENDING\n13|PENDING\n");
  EXPECT_EQ(q.at("12_1"), "COMPLETED");
  EXPECT_EQ(q.at("12_2"), "RUNNING");
  EXPECT_EQ(q.at("13"), "PENDING");
  // sacct --noheader --parsable2 --format=JobID,State: steps, reasons and pending ranges.
  const auto a = histvs::cli::parseJobStates(
      "12_1|COMPLETED\n12_1.batch|COMPLETED\n12_1.extern|COMPLETED\n12_2|CANCELLED by 0\n12_2.batch|CANCELLED\n"
      "12_[3-4%1]|PENDING\n13|PENDING\n");
  EXPECT_EQ(a.size(), 5u);
  EXPECT_EQ(a.at("12_2"), "CANCELLED");
  EXPECT_EQ(a.at("12_3"), "PENDING");
  EXPECT_EQ(a.at("12_4"), "PENDING");
  EXPECT_TRUE(histvs::cli::parseJobStates("Slurm accounting storage is disabled\n").empty());
}

TEST(Submit, BadInputExitsWithTwoAndASentence) {
  const auto bin = fakeSlurm(fresh("bad-bin"));
  const auto out = fresh("bad-out");
  const auto none = fresh("bad-empty-path");
  fs::create_directories(none);
  const std::string submit = kHistvs + " study submit ";
  const std::vector<std::pair<std::string, std::string>> cases{
      {submit + "--shards 2 --out " + out.string(), "needs a study"},
      {submit + "sweep --shards 2 --out " + out.string(), "Unknown study 'sweep'"},
      {submit + "compare " + kStudyOptions + " --shards 0 --out " + out.string(), "--shards must be at least 1"},
      {submit + "compare " + kStudyOptions + " --shards 5 --out " + out.string(),
       "more than the study's number of runs (4)"},
      {submit + "compare " + kStudyOptions + " --threads 4 --shards 2 --out " + out.string(), "--cpus-per-task"},
      {submit + "compare " + kStudyOptions + " --shard 1/2 --shards 2 --out " + out.string(), "--shards N splits"},
      {submit + "compare --methods nope --shards 2 --out " + out.string(), "Unknown method 'nope'"},
      {submit + "compare " + kStudyOptions + " --shards 2 --cpus-per-task 0 --out " + out.string(), "1..256"},
      {submit + "compare " + kStudyOptions + " --shards 2 --out '" + out.string() + " x'", "choose another --out"},
      {submit + "--resubmit " + out.string(), "no submitted study"},
      {kHistvs + " study status " + out.string(), "no submitted study"},
  };
  for (const auto& [cmd, message] : cases) {
    const auto r = shellOutput(withPath(bin, cmd));
    EXPECT_EQ(r.code, 2) << cmd << "\n" << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << cmd << "\n" << r.output;
  }
  const auto r = shellOutput("PATH='" + none.string() + "' " + submit + "compare " + kStudyOptions +
                             " --shards 2 --out " + out.string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("sbatch is not on PATH"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out / "submit.json"));
  EXPECT_FALSE(fs::exists(bin / "sbatch.log")) << "nothing may be submitted on bad input";
}

TEST(Submit, DryRunPrintsTheJobScriptsAndWritesNothing) {
  const auto out = fresh("dry");
  const auto r =
      shellOutput(kHistvs + " study submit compare " + kStudyOptions + " --shards 2 --cpus-per-task 3 " +
                  "--partition short --time 1:00:00 --sbatch=--account=vs --out " + out.string() + " --dry-run");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* s :
       {"#SBATCH --array=1-2", "#SBATCH --cpus-per-task=3", "#SBATCH --partition=short", "#SBATCH --time=1:00:00",
        "#SBATCH --account=vs", "--shard \"${SLURM_ARRAY_TASK_ID}/2\"", "--threads \"${SLURM_CPUS_PER_TASK:-1}\"",
        "study merge --no-plots --out", "--dependency=afterok:ARRAY_JOB --kill-on-invalid-dep=yes"})
    EXPECT_NE(r.output.find(s), std::string::npos) << s << "\n" << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Submit, TasksRunByHandMergeIntoTheUnsplitOutputAndOnlyFailedShardsAreResubmitted) {
  const auto bin = fakeSlurm(fresh("flow-bin"));
  const auto whole = fresh("flow-whole"), dir = fresh("flow");
  ASSERT_EQ(
      shell(kHistvs + " study compare " + kStudyOptions + " --threads 2 --out " + whole.string() + " > /dev/null"), 0);
  const std::string submit = kHistvs + " study submit compare " + kStudyOptions + " --shards 2 --out " + dir.string();
  auto r = shellOutput(withPath(bin, submit));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("array job: 100\nmerge job: 101\n"), std::string::npos) << r.output;
  EXPECT_EQ(slurp(bin / "sbatch.log"), "--parsable --array=1-2 " + (dir / "slurm/shard.sbatch").string() +
                                           "\n--parsable --dependency=afterok:100 --kill-on-invalid-dep=yes " +
                                           (dir / "slurm/merge.sbatch").string() + "\n");
  const nlohmann::json m = nlohmann::json::parse(slurp(dir / "submit.json"));
  EXPECT_EQ(m["runs"], 4);
  EXPECT_EQ(m["submissions"][0]["array_job"], "100");
  r = shellOutput(withPath(bin, submit));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("already holds a submitted study"), std::string::npos) << r.output;

  // Task 1 ran; task 2 is running and the merge waits.
  ASSERT_EQ(shell("SLURM_ARRAY_TASK_ID=1 SLURM_CPUS_PER_TASK=1 bash " + (dir / "slurm/shard.sbatch").string() +
                  " > /dev/null 2>&1"),
            0);
  std::ofstream(bin / "squeue.txt") << "100_1|COMPLETED\n100_2|RUNNING\n101|PENDING\n";
  r = shellOutput(withPath(bin, kHistvs + " study status " + dir.string()));
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("     1      2      2  done     100_1 COMPLETED"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("     2      2      0  running  100_2 RUNNING"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("merge: not merged (job 101 PENDING)"), std::string::npos) << r.output;
  r = shellOutput(withPath(bin, kHistvs + " study submit --resubmit " + dir.string()));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("Nothing to resubmit"), std::string::npos) << r.output;
  r = shellOutput(withPath(bin, kHistvs + " study submit --resubmit " + dir.string() + " --tasks 2"));
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("Shard 2 is still running"), std::string::npos) << r.output;

  // Task 2 was cancelled and its merge dropped: only shard 2 goes again.
  std::ofstream(bin / "squeue.txt") << "100_1|COMPLETED\n100_2|CANCELLED\n101|CANCELLED\n";
  r = shellOutput(withPath(bin, kHistvs + " study status " + dir.string()));
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("     2      2      0  failed   100_2 CANCELLED"), std::string::npos) << r.output;
  r = shellOutput(withPath(bin, kHistvs + " study submit --resubmit " + dir.string()));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("resubmitted shards 2 of 2\narray job: 102\nmerge job: 103\n"), std::string::npos)
      << r.output;
  EXPECT_NE(slurp(bin / "sbatch.log")
                .find("--parsable --array=2 " + (dir / "slurm/shard.sbatch").string() +
                      "\n--parsable --dependency=afterok:102 --kill-on-invalid-dep=yes"),
            std::string::npos)
      << slurp(bin / "sbatch.log");

  ASSERT_EQ(shell("SLURM_ARRAY_TASK_ID=2 SLURM_CPUS_PER_TASK=2 bash " + (dir / "slurm/shard.sbatch").string() +
                  " > /dev/null 2>&1"),
            0);
  ASSERT_EQ(shell("bash " + (dir / "slurm/merge.sbatch").string() + " > /dev/null 2>&1"), 0);
  EXPECT_EQ(slurp(dir / "results.csv"), slurp(whole / "results.csv"));
  EXPECT_EQ(slurp(dir / "summary.json"), slurp(whole / "summary.json"));
  std::ofstream(bin / "squeue.txt") << "102_2|COMPLETED\n103|COMPLETED\n";
  r = shellOutput(withPath(bin, kHistvs + " study status " + dir.string()));
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("merge: done (job 103 COMPLETED)\n2 of 2 shards done\n"), std::string::npos) << r.output;
}
