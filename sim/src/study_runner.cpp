#include "histvs_sim/study_runner.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <oneapi/tbb/parallel_for_each.h>
#include <oneapi/tbb/task_arena.h>
#include <set>
#include <sstream>
#include <stdexcept>

#include "histvs/error.hpp"
#include "histvs_sim/atomic_file.hpp"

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

std::vector<std::string> splitCsvLine(const std::string& line) {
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

int idOf(const StudyRow& row) { return std::stoi(field(row, "run")); }

}  // namespace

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
    auto cells = splitCsvLine(line);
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

StudyOutcome runStudy(const std::vector<StudyJob>& jobs, const StudyOptions& o) {
  if (o.threads < 1 || o.threads > 256) detail::fail("--threads must be in 1..256, got ", o.threads, ".");
  std::filesystem::create_directories(o.out_dir);
  const std::string log_path = (std::filesystem::path(o.out_dir) / "runs.log").string();

  // Rows already done: complete lines of the log (a line cut by a crash
  // has too few fields or no newline and is dropped).
  std::map<int, StudyRow> done;
  std::string header_text;
  if (std::filesystem::exists(log_path)) {
    std::ifstream in(log_path);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto last_newline = text.rfind('\n');
    text = last_newline == std::string::npos ? "" : text.substr(0, last_newline + 1);
    std::istringstream lines(text);
    std::string line;
    std::vector<std::string> header;
    while (std::getline(lines, line)) {
      auto cells = splitCsvLine(line);
      if (header.empty()) {
        header = cells;
        header_text = line + "\n";
        continue;
      }
      if (cells.size() != header.size() || cells == header) continue;
      StudyRow r;
      for (std::size_t i = 0; i < cells.size(); ++i) r.emplace_back(header[i], cells[i]);
      done[idOf(r)] = std::move(r);
    }
    // Rewrite the log without any torn tail so appends start on a clean line.
    writeFileAtomic(log_path, text);
  }

  std::vector<const StudyJob*> todo;
  StudyOutcome outcome;
  for (const StudyJob& j : jobs) {
    if (!o.shard.owns(j.id)) continue;
    if (done.count(j.id))
      ++outcome.skipped;
    else
      todo.push_back(&j);
  }

  const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  if (fd < 0) throw std::runtime_error("Cannot open '" + log_path + "' for appending.");
  std::mutex m;
  bool wrote_header = !header_text.empty();
  const auto start = std::chrono::steady_clock::now();
  const bool tty = ::isatty(STDERR_FILENO);
  int finished = 0;
  SignalGuard guard;
  auto runOne = [&](const StudyJob* job) {
    if (g_stop.load()) return;
    StudyRow row = job->run();
    std::lock_guard lock(m);
    std::string text;
    if (!wrote_header) {
      text = csvHeader(row);
      wrote_header = true;
    }
    text += csvLine(row);
    // One write per line: a line is in the log whole or not at all.
    if (::write(fd, text.data(), text.size()) != static_cast<ssize_t>(text.size()))
      throw std::runtime_error("Cannot append to '" + log_path + "'.");
    done[job->id] = std::move(row);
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
  ::fsync(fd);
  ::close(fd);
  if (!o.quiet && tty && finished) std::fprintf(stderr, "\n");
  outcome.ran = finished;
  outcome.interrupted = g_stop.load();
  for (auto& [id, row] : done)
    if (o.shard.owns(id)) outcome.rows.push_back(row);
  writeFileAtomic((std::filesystem::path(o.out_dir) / "results.csv").string(), rowsToCsv(outcome.rows));
  return outcome;
}

}  // namespace histvs::sim
