#pragma once
// The machinery every study shares: many independent closed-loop runs,
// spread over the cores, resumable, shardable, interrupt-safe, in a folder
// that one writer holds (study_folder.hpp).
//
// Each run has a stable id and is computed from its specification alone, so
// the rows do not depend on the thread count or on the shard split. Finished
// rows are appended to DIR/runs.log as they complete, one write and one sync
// per line, each line with its checksum (run_log.hpp). A rerun checks every
// logged row against the study (its run is one of the study's and this
// shard's, its identifying columns are that run's, it is logged once, its
// checksum holds), keeps the rows that pass and does the rest again; a row
// that fails is dropped with a warning naming its line and why. An
// interrupted run (SIGINT, SIGTERM) stops launching runs and lets the
// running ones finish; one killed outright leaves at most a cut last line.
// A run that throws is recorded as failed (its job's failed row, with the
// exception's sentence as its message) and the study goes on. results.csv
// is then written atomically, sorted by id.
#include <functional>
#include <string>
#include <vector>

namespace histvs::sim {

class StudyFolder;

// One result row: column names and values, in a fixed column order.
using StudyRow = std::vector<std::pair<std::string, std::string>>;

struct StudyJob {
  int id = 0;
  std::function<StudyRow()> run;
  // The columns of its rows that say which run this is (run, draw, method,
  // condition, ...) and their values: a logged row counts as this run's only
  // when it has them. Empty: the run id alone.
  StudyRow key{};
  // The row of this run when `run` throws: the columns of its rows, saying
  // it failed (stop_reason "error"). Empty: an exception stops the study.
  std::function<StudyRow()> failed{};
};

struct Shard {
  int index = 0;  // 0-based k of "--shard k/N" given 1-based on the command line
  int count = 1;
  bool owns(int id) const { return id % count == index; }
};

// "k/N" with 1 <= k <= N; throws InvalidArgument naming the text.
Shard parseShard(const std::string& text);

struct StudyOptions {
  int threads = 2;
  Shard shard;
  bool quiet = false;
  std::string label = "study";  // for the progress line and the warnings
};

struct StudyOutcome {
  // Every finished row of this shard, sorted by id; with a "message" column
  // when one of them failed (settleMessages).
  std::vector<StudyRow> rows;
  int ran = 0, skipped = 0;
  int failed = 0;  // rows of failed runs among `rows`
  bool interrupted = false;
  // What the rerun dropped from runs.log, and the runs that failed, as
  // printed on stderr.
  std::vector<std::string> warnings;
};

// Runs the jobs this shard owns that runs.log does not already hold, in the
// held folder, then removes summary.json (the callers write it from the
// rows, after) and writes results.csv. Throws ResourceError when a file
// cannot be read or written (the log then holds whole lines only).
StudyOutcome runStudy(const StudyFolder& folder, const std::vector<StudyJob>& jobs, const StudyOptions& options);

// The rows of failed runs carry their message in a last "message" column.
// Puts that column on every row (empty for runs that did not fail) when one
// of them has a message, and on none otherwise: the results of a study
// without failures have the columns they always had.
void settleMessages(std::vector<StudyRow>& rows);

// CSV text of rows (header from the first row).
std::string rowsToCsv(const std::vector<StudyRow>& rows);
// The cells of one line of a study's CSV files (no quoting: no cell holds a
// comma, oneLineMessage); an empty cell wherever two commas meet or one ends
// the line.
std::vector<std::string> csvCells(const std::string& line);
// Rows of a results.csv file; throws InvalidArgument on a malformed file.
std::vector<StudyRow> readRows(const std::string& path);
// Value of a column in a row; throws InvalidArgument if it is missing.
const std::string& field(const StudyRow& row, const std::string& name);

}  // namespace histvs::sim
