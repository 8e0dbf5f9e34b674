#pragma once
// histvs study submit and histvs study status (submit_command.cpp): a study
// as one Slurm job array, one shard per task, with a merge job after it, and
// where each shard of such a submission stands. The parsers are here so that
// the tests can feed them squeue and sacct output without a cluster.
#include <map>
#include <string>
#include <vector>

#include "commands.hpp"

namespace histvs::cli {

// Registers `submit` and `status` under the `study` command.
void addSubmitCommands(CLI::App& study, Run& run);

// The tasks of a Slurm array range list, sorted and without repeats: "1-3,7",
// or the bracketed form squeue and sacct print, "[1-3,7%2]" (the throttle
// after % is ignored). Throws InvalidArgument naming the text.
std::vector<int> parseTaskList(const std::string& text);

// "1-3,7" for {1, 2, 3, 7}: what sbatch --array takes.
std::string formatTaskList(const std::vector<int>& tasks);

// Slurm state by job id ("13", or "12_3" for task 3 of array job 12) from the
// lines of `squeue --noheader --array --states=all --format=%i|%T` or
// `sacct --noheader --parsable2 --format=JobID,State`: job steps (12_3.batch)
// are skipped, ranges of pending tasks (12_[3-5]) expanded, and a state is
// its first word ("CANCELLED by 0" is CANCELLED).
std::map<std::string, std::string> parseJobStates(const std::string& text);

}  // namespace histvs::cli
