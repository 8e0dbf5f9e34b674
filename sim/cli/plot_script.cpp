#include "plot_script.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>

extern char** environ;

namespace histvs::cli {

std::filesystem::path scriptPath(const std::string& name) {
  namespace fs = std::filesystem;
  if (const char* env = std::getenv("HISTVS_SCRIPTS")) return fs::path(env) / name;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / HISTVS_SCRIPTS_INSTALL_DIR / name;
    if (fs::exists(installed, ec)) return installed;
  }
  return fs::path(HISTVS_SCRIPTS_DIR) / name;
}

bool runPlotScript(const std::string& name, const std::vector<std::string>& args, const std::string& who) {
  const std::filesystem::path script = scriptPath(name);
  const char* python = "/usr/bin/python3";
  std::string later = std::string(python) + " " + script.string();
  for (const std::string& a : args) later += " " + a;
  if (!std::filesystem::exists(script) || !std::filesystem::exists(python)) {
    std::fprintf(stderr, "%s: no figures (%s or %s missing); draw them later with %s\n", who.c_str(), script.c_str(),
                 python, later.c_str());
    return false;
  }
  std::vector<std::string> words{python, script.string()};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  int status = 0;
  if (posix_spawn(&pid, python, nullptr, nullptr, argv.data(), environ) != 0 || waitpid(pid, &status, 0) < 0 ||
      !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "%s: drawing the figures failed; the results are complete.\n", who.c_str());
    return false;
  }
  return true;
}

}  // namespace histvs::cli
