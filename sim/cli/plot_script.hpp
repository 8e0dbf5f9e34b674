#pragma once
// The commands' figures are drawn by Python scripts with matplotlib
// (Debian's /usr/bin/python3): plot_study.py, plot_replay.py. They live in
// the source tree's scripts/, and in <prefix>/share/histvs/scripts beside an
// installed histvs (the Debian package's /usr/share/histvs/scripts).
#include <filesystem>
#include <string>
#include <vector>

namespace histvs::cli {

// Where script `name` is: in $HISTVS_SCRIPTS when that is set, else in
// share/histvs/scripts beside the running program's bin/ when it is there,
// else in the source tree this program was built from.
std::filesystem::path scriptPath(const std::string& name);

// Runs /usr/bin/python3 with the script and its arguments and waits for it.
// A result without its figure is still complete: a missing script or
// interpreter, or a failed script, is a notice on stderr (with the command
// to run later), never an error. Returns whether the script succeeded.
bool runPlotScript(const std::string& name, const std::vector<std::string>& args, const std::string& who);

}  // namespace histvs::cli
