#pragma once
// Helpers for the suites that drive the histvs program: read a file whole,
// run a shell command for its exit code, make an empty scratch folder.
#include <sys/wait.h>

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

// An empty folder under the temporary directory, named by the suite and the case.
inline std::filesystem::path freshDir(const std::string& suite, const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("histvs-" + suite + "-" + name);
  std::filesystem::remove_all(d);
  return d;
}

}  // namespace histvs::test
