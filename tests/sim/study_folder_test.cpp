// Study folders that cannot be corrupted (study_folder.hpp, run_log.hpp,
// study_runner.hpp): one writer per folder, rows that prove themselves, and
// a run that throws recorded as failed while the study goes on. The jobs
// here are synthetic (a row from the job's id, no servo), so every case is
// quick; the program-level cases are in study_crash_test.cpp.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "histvs/error.hpp"
#include "histvs_sim/files/resource_error.hpp"
#include "histvs_sim/studies/run_log.hpp"
#include "histvs_sim/studies/study_folder.hpp"
#include "histvs_sim/studies/study_runner.hpp"
#include "shell_support.hpp"

namespace {

using histvs::sim::StudyFolder;
using histvs::sim::StudyJob;
using histvs::sim::StudyRow;
using histvs::test::slurp;

std::filesystem::path fresh(const std::string& name) { return histvs::test::freshDir("study-folder-test", name); }

const nlohmann::json kDefinition = {{"study", "toy"}, {"seed", 1}, {"methods", {"a", "b"}}};

// Eight runs: run i has draw i / 2 and method a or b; its result is i * i,
// and runs listed in `throwing` throw. `calls` counts the runs done.
std::vector<StudyJob> toyJobs(std::atomic<int>& calls, const std::vector<int>& throwing = {}) {
  std::vector<StudyJob> jobs;
  for (int i = 0; i < 8; ++i) {
    const std::string method = i % 2 ? "b" : "a";
    StudyRow key{{"run", std::to_string(i)}, {"draw", std::to_string(i / 2)}, {"method", method}};
    const bool throws = std::find(throwing.begin(), throwing.end(), i) != throwing.end();
    jobs.push_back({i,
                    [&calls, key, i, throws] {
                      ++calls;
                      if (throws) throw histvs::InvalidArgument("The view went uniform, it has no gradient.");
                      StudyRow r = key;
                      r.emplace_back("result", std::to_string(i * i));
                      r.emplace_back("stop_reason", "converged");
                      return r;
                    },
                    key, [key] {
                      StudyRow r = key;
                      r.emplace_back("result", "");
                      r.emplace_back("stop_reason", "error");
                      return r;
                    }});
  }
  return jobs;
}

histvs::sim::StudyOutcome runToy(const std::filesystem::path& dir, std::atomic<int>& calls,
                                 const std::vector<int>& throwing = {}) {
  const StudyFolder folder(dir.string(), kDefinition);
  histvs::sim::StudyOptions o;
  o.threads = 1;  // the log in run order, so that the cases below know its lines
  o.quiet = true;
  return histvs::sim::runStudy(folder, toyJobs(calls, throwing), o);
}

std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l + "\n");
  return out;
}

void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

bool anyContains(const std::vector<std::string>& v, const std::string& needle) {
  return std::any_of(v.begin(), v.end(), [&](const std::string& s) { return s.find(needle) != std::string::npos; });
}

}  // namespace

TEST(StudyFolder, ASecondWriterIsRefusedNamingTheHolderUntilTheFirstLetsGo) {
  const auto dir = fresh("lock");
  {
    const StudyFolder first(dir.string(), kDefinition);
    try {
      const StudyFolder second(dir.string(), kDefinition);
      FAIL() << "a second writer took the folder";
    } catch (const histvs::sim::ResourceError& e) {
      EXPECT_NE(std::string(e.what()).find("is in use by process " + std::to_string(::getpid()) + " on host"),
                std::string::npos)
          << e.what();
    }
  }
  EXPECT_NO_THROW(StudyFolder(dir.string(), kDefinition));
}

TEST(StudyFolder, ADifferentStudyIsRefusedWithWhatDiffers) {
  const auto dir = fresh("definition");
  { const StudyFolder f(dir.string(), kDefinition); }
  nlohmann::json other = kDefinition;
  other["seed"] = 2;
  other["scales"] = {1, 2};
  try {
    const StudyFolder f(dir.string(), other);
    FAIL() << "a different study was accepted";
  } catch (const histvs::InvalidArgument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("describes a different study: scales is absent there and [1,2] here; seed is 1 there and 2 here"),
              std::string::npos)
        << m;
  }
  EXPECT_EQ(histvs::sim::definitionDifference(kDefinition, kDefinition), "");
}

TEST(StudyFolder, UnusableFoldersAreRefusedWithASentence) {
  const auto dir = fresh("unusable");
  std::filesystem::create_directories(dir);
  write(dir / "a-file", "");
  EXPECT_THROW(StudyFolder((dir / "a-file").string(), kDefinition), histvs::sim::ResourceError);
  EXPECT_THROW(StudyFolder((dir / "a-file" / "below").string(), kDefinition), histvs::sim::ResourceError);
  EXPECT_THROW(StudyFolder("/proc/histvs-study", kDefinition), histvs::sim::ResourceError);
  EXPECT_THROW(StudyFolder("", kDefinition), histvs::InvalidArgument);
}

TEST(RunLog, LinesCarryACrc32ThatFindsAnyChange) {
  EXPECT_EQ(histvs::sim::crc32("123456789"), 0xCBF43926u);  // the CRC-32 check value
  const StudyRow row{{"run", "3"}, {"method", "a"}};
  const std::string line = histvs::sim::runLogLine(row, "");
  EXPECT_EQ(line, "3,a,," + [&] {
    char b[9];
    std::snprintf(b, sizeof b, "%08x", histvs::sim::crc32("3,a,"));
    return std::string(b);
  }() + "\n");
  const histvs::sim::RunLog ok = histvs::sim::parseRunLog(histvs::sim::runLogHeader(row) + line);
  ASSERT_EQ(ok.entries.size(), 1u);
  EXPECT_TRUE(ok.problems.empty());
  std::string changed = line;
  changed[2] = 'b';
  const histvs::sim::RunLog bad = histvs::sim::parseRunLog(histvs::sim::runLogHeader(row) + changed);
  EXPECT_TRUE(bad.entries.empty());
  ASSERT_EQ(bad.problems.size(), 1u);
  EXPECT_NE(bad.problems[0].what.find("fails its checksum"), std::string::npos);
  EXPECT_EQ(histvs::sim::oneLineMessage("a, b\nc"), "a; b c");
}

TEST(StudyRunner, RowsThatDoNotProveThemselvesAreDroppedAndTheirRunsDoneAgain) {
  const auto clean = fresh("clean"), dir = fresh("tampered");
  std::atomic<int> calls{0};
  runToy(clean, calls);
  ASSERT_EQ(calls.load(), 8);
  std::vector<std::string> log = linesOf(slurp(clean / "runs.log"));
  ASSERT_EQ(log.size(), 9u);
  // Damage the log of a finished study as the issue did, and worse.
  std::vector<std::string> lines = log;
  lines[1][lines[1].find(",a,") + 1] = 'b';  // run 0's method edited: its checksum fails
  const StudyRow forged999{{"run", "999"}, {"draw", "0"}, {"method", "a"}, {"result", "0"}, {"stop_reason", "converged"}};
  const StudyRow forgedKey{{"run", "2"}, {"draw", "1"}, {"method", "b"}, {"result", "4"}, {"stop_reason", "converged"}};
  lines.push_back(histvs::sim::runLogLine(forged999, ""));  // a run the study does not have
  lines[3] = histvs::sim::runLogLine(forgedKey, "");      // run 2 with another method, checksum recomputed
  lines.push_back(log[5]);                                // run 4 a second time
  lines.push_back(log[6].substr(0, 5));                   // a line cut by a kill
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(clean / "study.json", dir / "study.json");
  std::string text;
  for (const std::string& l : lines) text += l;
  write(dir / "runs.log", text);
  calls = 0;
  const histvs::sim::StudyOutcome out = runToy(dir, calls);
  EXPECT_EQ(calls.load(), 2) << "runs 0 and 2 are done again, no other";
  EXPECT_EQ(out.skipped, 6);
  EXPECT_TRUE(anyContains(out.warnings, "runs.log line 2 fails its checksum")) << ::testing::PrintToString(out.warnings);
  EXPECT_TRUE(anyContains(out.warnings, "runs.log line 4 holds run 2 with method 'b', where the study's run 2 has 'a'"));
  EXPECT_TRUE(anyContains(out.warnings, "holds run 999, which is not a run of this study (8 runs); dropped."));
  EXPECT_TRUE(anyContains(out.warnings, "logs run 4 a second time"));
  EXPECT_TRUE(anyContains(out.warnings, "is cut short"));
  EXPECT_EQ(slurp(dir / "results.csv"), slurp(clean / "results.csv"));
  // The log was rewritten without them: a second resume has nothing to say.
  calls = 0;
  const histvs::sim::StudyOutcome again = runToy(dir, calls);
  EXPECT_EQ(calls.load(), 0);
  EXPECT_TRUE(again.warnings.empty()) << ::testing::PrintToString(again.warnings);
}

TEST(StudyRunner, ALogFromBeforeTheChecksumsIsCheckedAndRewrittenWithThem) {
  const auto clean = fresh("legacy-clean"), dir = fresh("legacy");
  std::atomic<int> calls{0};
  runToy(clean, calls);
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(clean / "study.json", dir / "study.json");
  // The old format: the rows' columns only.
  const std::string legacy = slurp(clean / "results.csv");
  write(dir / "runs.log", legacy);
  calls = 0;
  const histvs::sim::StudyOutcome out = runToy(dir, calls);
  EXPECT_EQ(calls.load(), 0);
  EXPECT_TRUE(anyContains(out.warnings, "written before its rows carried checksums"));
  EXPECT_EQ(slurp(dir / "runs.log").substr(0, slurp(dir / "runs.log").find('\n')),
            "run,draw,method,result,stop_reason,message,checksum");
  EXPECT_EQ(slurp(dir / "results.csv"), legacy);
}

TEST(StudyRunner, ARunThatThrowsIsRecordedAsFailedAndTheStudyGoesOn) {
  const auto dir = fresh("throwing");
  std::atomic<int> calls{0};
  const histvs::sim::StudyOutcome out = runToy(dir, calls, {3, 6});
  EXPECT_EQ(calls.load(), 8);
  EXPECT_EQ(out.failed, 2);
  ASSERT_EQ(out.rows.size(), 8u);
  const std::vector<std::string> csv = linesOf(slurp(dir / "results.csv"));
  ASSERT_EQ(csv.size(), 9u);
  EXPECT_EQ(csv[0], "run,draw,method,result,stop_reason,message\n");
  EXPECT_EQ(csv[4], "3,1,b,,error,The view went uniform; it has no gradient.\n");
  EXPECT_EQ(csv[5], "4,2,a,16,converged,\n");
  EXPECT_TRUE(anyContains(out.warnings, "run 3 (draw 1, method b) failed: The view went uniform"));
  // A failed run is a finished run: a resume does not do it again.
  calls = 0;
  const histvs::sim::StudyOutcome again = runToy(dir, calls, {3, 6});
  EXPECT_EQ(calls.load(), 0);
  EXPECT_EQ(again.failed, 2);
  // Without failures the results have no message column.
  const auto clean = fresh("not-throwing");
  runToy(clean, calls);
  EXPECT_EQ(linesOf(slurp(clean / "results.csv"))[0], "run,draw,method,result,stop_reason\n");
}

TEST(StudyRunner, AJobWithoutAFailedRowStopsTheStudyOnItsException) {
  const auto dir = fresh("no-failed-row");
  const StudyFolder folder(dir.string(), nullptr);
  std::vector<StudyJob> jobs{{0, [] { return StudyRow{{"run", "0"}}; }},
                             {1, []() -> StudyRow { throw std::runtime_error("boom"); }}};
  histvs::sim::StudyOptions o;
  o.quiet = true;
  EXPECT_THROW(histvs::sim::runStudy(folder, jobs, o), std::runtime_error);
}

TEST(StudyRunner, MessagesSettleOnEveryRowOrNone) {
  std::vector<StudyRow> rows{{{"run", "0"}}, {{"run", "1"}, {"message", "boom"}}, {{"run", "2"}, {"message", ""}}};
  histvs::sim::settleMessages(rows);
  for (const StudyRow& r : rows) EXPECT_EQ(r.back().first, "message");
  EXPECT_EQ(histvs::sim::field(rows[1], "message"), "boom");
  std::vector<StudyRow> none{{{"run", "0"}, {"message", ""}}, {{"run", "1"}}};
  histvs::sim::settleMessages(none);
  for (const StudyRow& r : none) EXPECT_EQ(r.size(), 1u);
}
