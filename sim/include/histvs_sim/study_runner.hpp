#pragma once
// The machinery every study shares: many independent closed-loop runs,
// spread over the cores, resumable, shardable, interrupt-safe.
//
// Each run has a stable id and is computed from its specification alone, so
// the rows do not depend on the thread count or on the shard split. Finished
// rows are appended (one write per line) to DIR/runs.log as they complete;
// a rerun skips the ids already there, and an interrupted run (SIGINT,
// SIGTERM) stops launching runs, lets the running ones finish, and leaves
// only complete lines. results.csv is then written atomically, sorted by id.
#include <functional>
#include <string>
#include <vector>

namespace histvs::sim {

// One result row: column names and values, in a fixed column order.
using StudyRow = std::vector<std::pair<std::string, std::string>>;

struct StudyJob {
  int id = 0;
  std::function<StudyRow()> run;
};

struct Shard {
  int index = 0;  // 0-based k of "--shard k/N" given 1-based on the command line
  int count = 1;
  bool owns(int id) const { return id % count == index; }
};

// "k/N" with 1 <= k <= N; throws InvalidArgument naming the text.
Shard parseShard(const std::string& text);

struct StudyOptions {
  std::string out_dir;
  int threads = 2;
  Shard shard;
  bool quiet = false;
  std::string label = "study";  // for the progress line
};

struct StudyOutcome {
  std::vector<StudyRow> rows;  // every finished row of this shard, sorted by id
  int ran = 0, skipped = 0;
  bool interrupted = false;
};

// Runs the jobs this shard owns that runs.log does not already hold, then
// writes results.csv. Throws std::runtime_error on I/O failure.
StudyOutcome runStudy(const std::vector<StudyJob>& jobs, const StudyOptions& options);

// CSV text of rows (header from the first row).
std::string rowsToCsv(const std::vector<StudyRow>& rows);
// Rows of a results.csv or runs.log file; throws InvalidArgument on a malformed file.
std::vector<StudyRow> readRows(const std::string& path);
// Value of a column in a row; throws InvalidArgument if it is missing.
const std::string& field(const StudyRow& row, const std::string& name);

}  // namespace histvs::sim
