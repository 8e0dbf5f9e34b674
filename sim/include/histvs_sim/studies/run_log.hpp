#pragma once
// runs.log, the journal of a study's finished runs (study_runner.hpp): a
// header line, then one line per run as it finishes. Each line ends with the
// run's message (empty unless the run failed, study_runner.hpp) and a CRC-32
// of the line before it, so that a line cut by a crash, or changed after it
// was written, is found when the study resumes.
//
//   run,draw,method,...,stop_reason,message,checksum
//   0,0,photometric,...,converged,,1c291ca3
//
// Logs written before the checksums have neither column; their rows are read
// unchecked (the runner still checks them against the study).
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "histvs_sim/studies/study_runner.hpp"

namespace histvs::sim {

// CRC-32 (IEEE 802.3, as zlib's crc32 and Python's zlib.crc32).
std::uint32_t crc32(std::string_view bytes);

// The header line of a log of rows with these columns.
std::string runLogHeader(const StudyRow& row);
// The line of a finished row; `message` must hold no comma or newline
// (oneLineMessage).
std::string runLogLine(const StudyRow& row, const std::string& message);
// `text` as a CSV cell of one line: commas become semicolons, line breaks
// spaces.
std::string oneLineMessage(std::string text);

struct RunLogEntry {
  int line = 0;  // 1-based line number in the file
  StudyRow row;  // the columns of the header, less message and checksum
  std::string message;
};

struct RunLogProblem {
  int line = 0;
  std::string what;  // "has 3 fields, the header 20", "fails its checksum", ...
};

struct RunLog {
  std::vector<std::string> columns;  // of the rows, less message and checksum
  bool checksummed = false;          // the log has message and checksum columns
  std::vector<RunLogEntry> entries;  // lines that hold a whole, intact row
  std::vector<RunLogProblem> problems;
};

// Parses a log's text. A last line without its newline (a write cut by a
// kill) is a problem like any other line that fails; repeated headers (a log
// resumed before the checksums) are skipped.
RunLog parseRunLog(const std::string& text);

}  // namespace histvs::sim
