#pragma once
// Each subcommand registers its options on the root app and fills `run`
// with what to do once parsing succeeded. run() returns the exit code:
// 0 success, 1 a run that did not converge, 2 bad input.
#include <CLI/CLI.hpp>
#include <functional>

namespace histvs::cli {

using Run = std::function<int()>;

void addServoCommand(CLI::App& root, Run& run);
void addStudyCommand(CLI::App& root, Run& run);
void addFidelityCommand(CLI::App& root, Run& run);
void addRenderCommand(CLI::App& root, Run& run);

}  // namespace histvs::cli
