#pragma once
// Helpers for the suites that drive the histvs program: read a file whole,
// run a shell command for its exit code (and its output), make an empty
// scratch folder.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace histvs::test {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline int shell(const std::string& cmd) {
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

struct ShellResult {
  int code;
  std::string output;  // standard output and standard error, interleaved
};

inline ShellResult shellOutput(const std::string& cmd) {
  std::FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return {-1, ""};
  std::string out;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// An empty folder under the temporary directory, named by the suite and the case.
inline std::filesystem::path freshDir(const std::string& suite, const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("histvs-" + suite + "-" + name);
  std::filesystem::remove_all(d);
  return d;
}

}  // namespace histvs::test
