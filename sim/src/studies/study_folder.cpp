#include "histvs_sim/studies/study_folder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include "histvs/error.hpp"
#include "histvs_sim/files/atomic_file.hpp"
#include "histvs_sim/files/resource_error.hpp"
#include "histvs_sim/studies/output_folder.hpp"

namespace histvs::sim {

namespace {

// Who this process is, as the lock file holds it and a refusal quotes it.
std::string holderRecord() {
  char host[256] = {};
  ::gethostname(host, sizeof host - 1);
  char since[32] = {};
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  ::gmtime_r(&now, &utc);
  std::strftime(since, sizeof since, "%Y-%m-%d %H:%M:%S UTC", &utc);
  return "process " + std::to_string(::getpid()) + " on host " + host + " (since " + since + ")";
}

// The holder's record. It writes it just after taking the lock, so an empty
// file is a holder of a moment ago: read again for a while.
std::string holderOf(int fd) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    char buf[512] = {};
    const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
    if (n > 0) {
      std::string s(buf, static_cast<std::size_t>(n));
      while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
      if (!s.empty()) return s;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return "another process (which has not written its id into the lock file)";
}

std::string shortDump(const nlohmann::json& v) {
  std::string s = v.dump();
  if (s.size() > 120) s = s.substr(0, 117) + "...";
  return s;
}

}  // namespace

std::string definitionDifference(const nlohmann::json& stored, const nlohmann::json& given) {
  if (stored == given) return "";
  if (!stored.is_object() || !given.is_object())
    return "it holds " + shortDump(stored) + " and this study is " + shortDump(given);
  std::set<std::string> keys;
  for (const auto& [k, v] : stored.items()) keys.insert(k);
  for (const auto& [k, v] : given.items()) keys.insert(k);
  std::string out;
  for (const std::string& k : keys) {
    const bool in_stored = stored.contains(k), in_given = given.contains(k);
    if (in_stored && in_given && stored[k] == given[k]) continue;
    out += out.empty() ? "" : "; ";
    out += k + " is " + (in_stored ? shortDump(stored[k]) : std::string("absent")) + " there and " +
           (in_given ? shortDump(given[k]) : std::string("absent")) + " here";
  }
  return out;
}

StudyFolder::StudyFolder(const std::string& dir, const nlohmann::json& definition, const std::string& option)
    : dir_(dir) {
  createOutputFolder(option, dir);
  const std::string lock = path("study.lock");
  lock_fd_ = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock_fd_ < 0) throw ResourceError("Cannot open the study folder's lock '" + lock + "': " + std::strerror(errno) + ".");
  if (::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    const std::string holder = error == EWOULDBLOCK ? holderOf(lock_fd_) : "";
    ::close(lock_fd_);
    if (error == EWOULDBLOCK)
      throw ResourceError("The study folder '" + dir + "' is in use by " + holder +
                          ": one study writes into a folder at a time; wait for it to end, or give another " + option +
                          ".");
    throw ResourceError("Cannot lock the study folder '" + dir + "' (" + lock + "): " + std::strerror(error) + ".");
  }
  try {
    const std::string record = holderRecord() + "\n";
    if (::ftruncate(lock_fd_, 0) != 0 ||
        ::pwrite(lock_fd_, record.data(), record.size(), 0) != static_cast<ssize_t>(record.size()))
      throw ResourceError("Cannot write the study folder's lock '" + lock + "': " + std::strerror(errno) + ".");
    if (definition.is_null()) return;
    const std::string def = path("study.json");
    if (std::filesystem::exists(def)) {
      std::ifstream in(def);
      if (!in) throw ResourceError("Cannot read '" + def + "': " + std::strerror(errno) + ".");
      nlohmann::json stored;
      try {
        stored = nlohmann::json::parse(in);
      } catch (const nlohmann::json::exception& e) {
        detail::fail("'", def, "' is not valid JSON (", e.what(), "); remove that folder or give another ", option, ".");
      }
      const std::string difference = definitionDifference(stored, definition);
      if (!difference.empty())
        detail::fail("'", def, "' describes a different study: ", difference, ". Give another ", option,
                     ", or remove that folder to start over.");
    } else {
      writeFileAtomic(def, definition.dump(2) + "\n");
    }
  } catch (...) {
    ::close(lock_fd_);
    throw;
  }
}

StudyFolder::~StudyFolder() { ::close(lock_fd_); }

std::string StudyFolder::path(const std::string& name) const { return (std::filesystem::path(dir_) / name).string(); }

void StudyFolder::remove(const std::string& name) const {
  std::error_code ec;
  if (!std::filesystem::remove(path(name), ec) && ec)
    throw ResourceError("Cannot remove '" + path(name) + "': " + ec.message() + ".");
}

}  // namespace histvs::sim
