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
void addOcclusionFidelityCommand(CLI::App& root, Run& run);
void addRenderCommand(CLI::App& root, Run& run);
void addReplayCommand(CLI::App& root, Run& run);

// The histvs program's root app with every subcommand registered.
void addAllCommands(CLI::App& app, Run& run);

// Parses argv and runs the chosen command; the exit code of the program
// (0 success, 1 not converged or incomplete, 2 bad input, 130 interrupted).
// Never throws: errors are printed to stderr with what was wrong.
int runCommandLine(int argc, const char* const* argv);

}  // namespace histvs::cli
