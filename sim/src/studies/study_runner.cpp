#include "histvs_sim/studies/study_runner.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <oneapi/tbb/parallel_for_each.h>
#include <oneapi/tbb/task_arena.h>

#include "histvs/error.hpp"
#include "histvs_sim/files/atomic_file.hpp"
#include "histvs_sim/files/resource_error.hpp"
#include "histvs_sim/studies/run_log.hpp"
#include "histvs_sim/studies/study_folder.hpp"

namespace histvs::sim {

namespace {

std::atomic<bool> g_stop{false};

extern "C" void onSignal(int) { g_stop.store(true); }

// Installs the SIGINT/SIGTERM handlers for the lifetime of a study.
struct SignalGuard {
  struct sigaction old_int {}, old_term {};
  SignalGuard() {
    g_stop.store(false);
    struct sigaction sa {};
    sa.sa_handler = onSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int);
    sigaction(SIGTERM, &sa, &old_term);
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  }
};

std::string csvLine(const StudyRow& row) {
  std::string s;
  for (std::size_t i = 0; i < row.size(); ++i) s += (i ? "," : "") + row[i].second;
  return s + "\n";
}

std::string csvHeader(const StudyRow& row) {
  std::string s;
  for (std::size_t i = 0; i < row.size(); ++i) s += (i ? "," : "") + row[i].first;
  return s + "\n";
}

std::vector<std::string> namesOf(const StudyRow& row) {
  std::vector<std::string> out;
  for (const auto& [name, value] : row) out.push_back(name);
  return out;
}

// A run id as the log writes it: decimal digits, nothing else.
bool parseId(const std::string& text, int& id) {
  if (text.empty() || text.size() > 9 || !std::all_of(text.begin(), text.end(), ::isdigit)) return false;
  id = std::stoi(text);
  return true;
}

// "run 39 (draw 4, method orientation-zncc, condition nominal)".
std::string describe(const StudyJob& job) {
  std::string s = "run " + std::to_string(job.id);
  std::string rest;
  for (const auto& [name, value] : job.key)
    if (name != "run") rest += (rest.empty() ? "" : ", ") + name + " " + value;
  return rest.empty() ? s : s + " (" + rest + ")";
}

std::string readLog(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ResourceError("Cannot read '" + path + "': " + std::strerror(errno) + ".");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A finished run as the log holds it.
struct Logged {
  StudyRow row;
  std::string message;
};

// The append-only side of runs.log: one write and one sync per line, and a
// write cut short (a full disk) taken back, so the log holds whole lines.
class LogAppender {
 public:
  explicit LogAppender(std::string path) : path_(std::move(path)) {
    fd_ = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0) throw ResourceError("Cannot open '" + path_ + "' for appending: " + std::strerror(errno) + ".");
    struct stat st {};
    empty_ = ::fstat(fd_, &st) == 0 && st.st_size == 0;
  }
  ~LogAppender() { ::close(fd_); }
  LogAppender(const LogAppender&) = delete;
  LogAppender& operator=(const LogAppender&) = delete;

  bool empty() const { return empty_; }

  void append(const std::string& text) {
    struct stat st {};
    if (::fstat(fd_, &st) != 0) fail(errno, "");
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd_, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const int error = n < 0 ? errno : ENOSPC;
        const bool taken_back = ::ftruncate(fd_, st.st_size) == 0;
        fail(error, taken_back ? "" : "; the line cut short stays in it, and a resume drops it");
      }
      done += static_cast<std::size_t>(n);
    }
    if (::fdatasync(fd_) != 0) fail(errno, "");
    empty_ = false;
  }

 private:
  [[noreturn]] void fail(int error, const std::string& more) const {
    throw ResourceError("Cannot append to '" + path_ + "': " + std::strerror(error) + more + ".");
  }
  std::string path_;
  int fd_ = -1;
  bool empty_ = true;
};

// Why a logged row is not the run it claims to be of this shard's study, or
// empty when it is.
std::string problemOf(const StudyRow& row, const std::map<int, const StudyJob*>& by_id, const Shard& shard,
                      const std::map<int, Logged>& done) {
  const auto run = std::find_if(row.begin(), row.end(), [](const auto& c) { return c.first == "run"; });
  int id = 0;
  if (run == row.end() || !parseId(run->second, id)) return "has no run id; dropped.";
  const auto job = by_id.find(id);
  if (job == by_id.end())
    return "holds run " + run->second + ", which is not a run of this study (" + std::to_string(by_id.size()) +
           " runs); dropped.";
  if (!shard.owns(id)) return "holds run " + run->second + ", which belongs to another shard; dropped.";
  if (done.count(id)) return "logs run " + run->second + " a second time; dropped.";
  for (const auto& column : job->second->key) {
    const auto c = std::find_if(row.begin(), row.end(), [&](const auto& x) { return x.first == column.first; });
    if (c == row.end() || c->second != column.second)
      return "holds run " + run->second + " with " + column.first + " '" + (c == row.end() ? "" : c->second) +
             "', where the study's run " + run->second + " has '" + column.second + "'; dropped, the run is done again.";
  }
  return "";
}

// The runs already done: the logged rows that prove themselves (run_log.hpp
// and problemOf), each other line dropped with a warning. The log is
// rewritten with the rows kept when any was dropped or it predates the
// checksums, so that appends start on a clean line and a dropped row is not
// read again.
std::map<int, Logged> loggedRuns(const std::string& log_path, const std::vector<StudyJob>& jobs,
                                 const std::map<int, const StudyJob*>& by_id, const Shard& shard,
                                 const std::function<void(const std::string&)>& warn) {
  std::map<int, Logged> done;
  if (!std::filesystem::exists(log_path)) return done;
  RunLog log = parseRunLog(readLog(log_path));
  bool rewrite = !log.checksummed || !log.problems.empty();
  for (const RunLogProblem& p : log.problems)
    warn("runs.log line " + std::to_string(p.line) + " " + p.what + "; dropped, the run it held is done again.");
  const std::vector<std::string> columns =
      !jobs.empty() && jobs.front().failed ? namesOf(jobs.front().failed()) : std::vector<std::string>{};
  if (!columns.empty() && !log.entries.empty() && log.columns != columns) {
    warn("runs.log's columns are not this study's; its " + std::to_string(log.entries.size()) +
         " rows are dropped and their runs done again.");
    log.entries.clear();
    rewrite = true;
  }
  if (!log.checksummed && !log.entries.empty())
    warn("runs.log was written before its rows carried checksums: its rows are checked against the study and "
         "written again with theirs.");
  std::string kept;
  for (RunLogEntry& e : log.entries) {
    const std::string problem = problemOf(e.row, by_id, shard, done);
    if (!problem.empty()) {
      warn("runs.log line " + std::to_string(e.line) + " " + problem);
      rewrite = true;
      continue;
    }
    kept += (kept.empty() ? runLogHeader(e.row) : "") + runLogLine(e.row, e.message);
    const int id = std::stoi(field(e.row, "run"));
    done[id] = {std::move(e.row), std::move(e.message)};
  }
  if (rewrite) writeFileAtomic(log_path, kept);
  return done;
}

}  // namespace

std::vector<std::string> csvCells(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

Shard parseShard(const std::string& text) {
  const auto slash = text.find('/');
  int k = 0, n = 0;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    std::size_t a = 0, b = 0;
    k = std::stoi(text.substr(0, slash), &a);
    n = std::stoi(text.substr(slash + 1), &b);
    if (a != slash || b != text.size() - slash - 1) throw std::invalid_argument("trailing text");
  } catch (const std::exception&) {
    detail::fail("--shard expects k/N with 1 <= k <= N, got '", text, "'.");
  }
  if (n < 1 || k < 1 || k > n) detail::fail("--shard expects k/N with 1 <= k <= N, got '", text, "'.");
  return {k - 1, n};
}

const std::string& field(const StudyRow& row, const std::string& name) {
  for (const auto& [k, v] : row)
    if (k == name) return v;
  detail::fail("A study row has no column '", name, "'.");
}

void settleMessages(std::vector<StudyRow>& rows) {
  bool any = false;
  for (const StudyRow& r : rows)
    for (const auto& [k, v] : r) any = any || (k == "message" && !v.empty());
  for (StudyRow& r : rows) {
    std::string message;
    const auto it = std::find_if(r.begin(), r.end(), [](const auto& c) { return c.first == "message"; });
    if (it != r.end()) {
      message = it->second;
      r.erase(it);
    }
    if (any) r.emplace_back("message", message);
  }
}

std::string rowsToCsv(const std::vector<StudyRow>& rows) {
  if (rows.empty()) return "";
  std::string s = csvHeader(rows.front());
  for (const StudyRow& r : rows) s += csvLine(r);
  return s;
}

std::vector<StudyRow> readRows(const std::string& path) {
  std::ifstream in(path);
  if (!in) detail::fail("Cannot read study results '", path, "'.");
  std::string line;
  std::vector<std::string> header;
  std::vector<StudyRow> rows;
  int n = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.empty()) continue;
    auto cells = csvCells(line);
    if (header.empty()) {
      header = cells;
      continue;
    }
    if (cells == header) continue;  // a log may repeat its header after a resume
    if (cells.size() != header.size())
      detail::fail("Study file '", path, "' line ", n, " has ", cells.size(), " fields, the header ", header.size(), ".");
    StudyRow r;
    for (std::size_t i = 0; i < cells.size(); ++i) r.emplace_back(header[i], cells[i]);
    rows.push_back(std::move(r));
  }
  return rows;
}

StudyOutcome runStudy(const StudyFolder& folder, const std::vector<StudyJob>& jobs, const StudyOptions& o) {
  if (o.threads < 1 || o.threads > 256) detail::fail("--threads must be in 1..256, got ", o.threads, ".");
  std::map<int, const StudyJob*> by_id;
  for (const StudyJob& j : jobs)
    if (!by_id.emplace(j.id, &j).second) detail::fail("Two runs of the study have the id ", j.id, ".");
  const std::string log_path = folder.path("runs.log");

  StudyOutcome outcome;
  std::mutex m;  // the log, `done`, the counters and the warnings
  auto warn = [&](const std::string& w) {
    outcome.warnings.push_back(w);
    std::fprintf(stderr, "histvs %s: %s\n", o.label.c_str(), w.c_str());
  };
  std::map<int, Logged> done = loggedRuns(log_path, jobs, by_id, o.shard, warn);

  std::vector<const StudyJob*> todo;
  for (const StudyJob& j : jobs) {
    if (!o.shard.owns(j.id)) continue;
    if (done.count(j.id))
      ++outcome.skipped;
    else
      todo.push_back(&j);
  }

  LogAppender log(log_path);
  const auto start = std::chrono::steady_clock::now();
  const bool tty = ::isatty(STDERR_FILENO);
  int finished = 0;
  SignalGuard guard;
  auto runOne = [&](const StudyJob* job) {
    if (g_stop.load()) return;
    Logged l;
    bool threw = false;
    try {
      l.row = job->run();
    } catch (const std::exception& e) {
      if (!job->failed) throw;
      threw = true;
      l.message = e.what();
    } catch (...) {
      if (!job->failed) throw;
      threw = true;
      l.message = "an exception that is not a std::exception";
    }
    if (threw) {
      l.message = oneLineMessage(l.message.empty() ? "an exception without a message" : l.message);
      l.row = job->failed();
    }
    std::lock_guard lock(m);
    log.append((log.empty() ? runLogHeader(l.row) : "") + runLogLine(l.row, l.message));
    if (!l.message.empty())
      warn(describe(*job) + " failed: " + l.message + " It is recorded as failed (stop_reason error) and the "
           "study goes on.");
    done[job->id] = std::move(l);
    ++finished;
    if (!o.quiet) {
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const double eta = el / finished * (static_cast<double>(todo.size()) - finished);
      std::fprintf(stderr, "%s%s: %d/%zu runs (%d skipped), %.0f s elapsed, about %.0f s left%s", tty ? "\r" : "",
                   o.label.c_str(), finished, todo.size(), outcome.skipped, el, eta, tty ? "   " : "\n");
      std::fflush(stderr);
    }
  };
  tbb::task_arena arena(o.threads);
  arena.execute([&] { tbb::parallel_for_each(todo.begin(), todo.end(), runOne); });
  if (!o.quiet && tty && finished) std::fprintf(stderr, "\n");
  outcome.ran = finished;
  outcome.interrupted = g_stop.load();
  for (auto& [id, l] : done) {
    outcome.rows.push_back(l.row);
    if (!l.message.empty()) {
      outcome.rows.back().emplace_back("message", l.message);
      ++outcome.failed;
    }
  }
  settleMessages(outcome.rows);
  // The summary callers write from these rows goes first, so that a folder
  // whose summary.json is there holds the results.csv it summarises.
  folder.remove("summary.json");
  writeFileAtomic(folder.path("results.csv"), rowsToCsv(outcome.rows));
  return outcome;
}

}  // namespace histvs::sim
