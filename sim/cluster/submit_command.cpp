// histvs study submit | status: a study too big for one machine as one Slurm
// job array (task K runs shard K of N with the threads its allocation has)
// and a merge job that depends on the array, and where each shard stands.
//
// Everything lives in the submission folder: submit.json (the study, the
// shard count and every job submitted for it), the job scripts in slurm/
// (sbatch-able by hand), each task's study folder in shards/K, the Slurm logs
// in slurm/, and once the merge job ran, the files an unsplit run writes.
// The study runner's resume is what makes a resubmitted task cheap: it skips
// the runs its shard folder's runs.log already holds.
#include "submit_command.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "histvs/error.hpp"
#include "histvs_sim/files/atomic_file.hpp"
#include "histvs_sim/studies/output_folder.hpp"
#include "histvs_sim/studies/study_runner.hpp"

extern char** environ;

namespace histvs::cli {

namespace fs = std::filesystem;

namespace {

struct SubmitArgs {
  std::string study;
  std::vector<std::string> study_args;
  int shards = 0;
  std::string out;
  int cpus_per_task = 2;
  std::string partition;
  std::string time;
  std::vector<std::string> sbatch;
  std::string histvs;
  std::string resubmit;
  std::string tasks;
  bool dry_run = false;
};

// ---- processes ----

struct Output {
  int code = -1;  // exit code; -1 when it could not start or was killed
  std::string out;
};

// Runs args[0], looked up on PATH, with stdin inherited; returns its exit
// code and standard output. Its standard error goes to ours, or nowhere for
// queries whose complaints mean only "no information" (sacct without
// accounting, squeue with the controller down).
Output capture(const std::vector<std::string>& args, bool keep_stderr = true) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("Cannot create a pipe to run " + args.front() + ".");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, fds[0]);
  posix_spawn_file_actions_addclose(&actions, fds[1]);
  if (!keep_stderr) posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  std::vector<std::string> copy = args;
  std::vector<char*> argv;
  for (std::string& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[1]);
  Output r;
  char buf[4096];
  ssize_t n = 0;
  while (spawned == 0 && ((n = ::read(fds[0], buf, sizeof buf)) > 0 || (n < 0 && errno == EINTR)))
    if (n > 0) r.out.append(buf, static_cast<std::size_t>(n));
  ::close(fds[0]);
  if (spawned != 0) return r;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) r.code = WEXITSTATUS(status);
  return r;
}

bool onPath(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string d;
  while (std::getline(dirs, d, ':')) {
    const fs::path p = fs::path(d.empty() ? "." : d) / name;
    if (::access(p.c_str(), X_OK) == 0 && fs::is_regular_file(p)) return true;
  }
  return false;
}

std::string shellQuote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=/.,:@") ==
                        std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string commandLine(const std::vector<std::string>& args) {
  std::string s;
  for (const std::string& a : args) {
    if (!s.empty()) s += ' ';
    s += shellQuote(a);
  }
  return s;
}

// ---- the submission folder ----

fs::path manifestPath(const fs::path& dir) { return dir / "submit.json"; }
fs::path shardScript(const fs::path& dir) { return dir / "slurm" / "shard.sbatch"; }
fs::path mergeScript(const fs::path& dir) { return dir / "slurm" / "merge.sbatch"; }
fs::path shardDir(const fs::path& dir, int k) { return dir / "shards" / std::to_string(k); }

nlohmann::json readManifest(const fs::path& dir) {
  const fs::path p = manifestPath(dir);
  std::ifstream in(p);
  if (!in)
    detail::fail("'", dir.string(), "' holds no submitted study (no submit.json); give the --out of a study submit.");
  try {
    nlohmann::json m = nlohmann::json::parse(in);
    (void)m.at("study").get<std::string>();
    (void)m.at("shards").get<int>();
    (void)m.at("runs").get<std::size_t>();
    (void)m.at("submissions").at(0).at("array_job").get<std::string>();
    return m;
  } catch (const nlohmann::json::exception& e) {
    detail::fail("'", p.string(), "' is not a study submit record: ", e.what());
  }
}

void writeManifest(const fs::path& dir, const nlohmann::json& m) {
  sim::writeFileAtomic(manifestPath(dir).string(), m.dump(2) + "\n");
}

// Distinct run ids on the complete lines of a study's runs.log or
// results.csv; a line torn by a kill, or a repeated header, does not count.
std::size_t countRuns(const fs::path& p) {
  std::ifstream in(p);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::istringstream lines(text.substr(0, text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1));
  std::string line;
  if (!std::getline(lines, line)) return 0;
  const std::vector<std::string> header = sim::csvCells(line);
  const auto run = std::find(header.begin(), header.end(), "run");
  if (run == header.end()) return 0;
  std::set<std::string> ids;
  while (std::getline(lines, line)) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = sim::csvCells(line);
    if (cells.size() == header.size() && cells != header) ids.insert(cells[run - header.begin()]);
  }
  return ids.size();
}

// ---- where a submission stands ----

struct ShardStatus {
  std::size_t runs = 0;    // runs this shard owns
  std::size_t logged = 0;  // finished runs in its runs.log
  bool complete = false;   // its results.csv holds all its runs: what the merge reads
  std::string job;         // "12_3": the latest array task submitted for it
  std::string slurm;       // that task's Slurm state, empty when Slurm does not say
  std::string state;       // done, pending, running, failed, or unknown when Slurm cannot be asked
};

struct Survey {
  std::vector<ShardStatus> shards;  // shard K at K - 1
  std::string merge_job, merge_slurm;
  bool merged = false;
  bool slurm_answered = false;  // squeue answered: a shard it does not list is not queued
};

bool isPending(const std::string& state) { return state == "PENDING" || state == "REQUEUE_HOLD"; }

// States of a job that is still queued or running, as squeue prints them.
bool isActive(const std::string& state) {
  static const std::set<std::string> active{"PENDING",   "RUNNING",   "CONFIGURING",  "COMPLETING",
                                            "SUSPENDED", "REQUEUED",  "REQUEUE_HOLD", "RESIZING",
                                            "SIGNALING", "STAGE_OUT", "STOPPED"};
  return active.count(state) > 0;
}

Survey survey(const fs::path& dir, const nlohmann::json& m) {
  const int n = m["shards"].get<int>();
  const auto runs = m["runs"].get<std::size_t>();
  Survey s;
  s.shards.resize(static_cast<std::size_t>(n));
  std::vector<std::string> jobs;
  for (const nlohmann::json& sub : m["submissions"]) {
    const std::string array = sub["array_job"].get<std::string>();
    if (!array.empty()) {
      jobs.push_back(array);
      for (int k : parseTaskList(sub["tasks"].get<std::string>()))
        if (k >= 1 && k <= n) s.shards[static_cast<std::size_t>(k - 1)].job = array + "_" + std::to_string(k);
    }
    if (sub.contains("merge_job") && !sub["merge_job"].get<std::string>().empty()) {
      s.merge_job = sub["merge_job"].get<std::string>();
      jobs.push_back(s.merge_job);
    }
  }

  // squeue knows queued, running and recently finished jobs; sacct, where
  // the cluster keeps accounting, the older ones.
  std::map<std::string, std::string> states;
  if (onPath("squeue")) {
    const Output q = capture(
        {"squeue", "--noheader", "--array", "--states=all", "--format=%i|%T", "--user=" + std::to_string(::getuid())},
        false);
    if (q.code == 0) {
      s.slurm_answered = true;
      states = parseJobStates(q.out);
    }
  }
  if (onPath("sacct") && !jobs.empty()) {
    std::string list;
    for (const std::string& j : jobs) {
      if (!list.empty()) list += ',';
      list += j;
    }
    const Output a = capture({"sacct", "--noheader", "--parsable2", "--format=JobID,State", "--jobs=" + list}, false);
    if (a.code == 0) states.merge(parseJobStates(a.out));
  }
  const auto stateOf = [&](const std::string& job) {
    const auto it = states.find(job);
    return it == states.end() ? std::string() : it->second;
  };

  for (int k = 1; k <= n; ++k) {
    ShardStatus& sh = s.shards[static_cast<std::size_t>(k - 1)];
    const sim::Shard owner{k - 1, n};
    for (std::size_t id = 0; id < runs; ++id) sh.runs += owner.owns(static_cast<int>(id)) ? 1 : 0;
    sh.logged = countRuns(shardDir(dir, k) / "runs.log");
    sh.complete = countRuns(shardDir(dir, k) / "results.csv") == sh.runs;
    sh.slurm = stateOf(sh.job);
    if (sh.complete)
      sh.state = "done";
    else if (isActive(sh.slurm))
      sh.state = isPending(sh.slurm) ? "pending" : "running";
    else
      sh.state = s.slurm_answered || !sh.slurm.empty() ? "failed" : "unknown";
  }
  s.merge_slurm = stateOf(s.merge_job);
  s.merged = fs::exists(dir / "summary.json") && countRuns(dir / "results.csv") == runs;
  return s;
}

// ---- the job scripts ----

// Slurm reads #SBATCH lines and expands %-patterns in file names, so the
// folder goes into them as it is; refuse what would not survive that.
void checkFolderName(const fs::path& dir) {
  if (dir.string().find_first_of(" \t\n'\"\\%$`") != std::string::npos)
    detail::fail("The submission folder '", dir.string(),
                 "' has a character that #SBATCH lines and Slurm's file patterns cannot hold "
                 "(blank, quote, backslash, %, $ or `); choose another --out.");
}

std::string directives(const std::string& name, int cpus, const std::string& log, const nlohmann::json& slurm) {
  std::string s = "#SBATCH --job-name=" + name + "\n#SBATCH --cpus-per-task=" + std::to_string(cpus) +
                  "\n#SBATCH --output=" + log + "\n";
  if (!slurm["partition"].get<std::string>().empty())
    s += "#SBATCH --partition=" + slurm["partition"].get<std::string>() + "\n";
  if (!slurm["time"].get<std::string>().empty()) s += "#SBATCH --time=" + slurm["time"].get<std::string>() + "\n";
  for (const nlohmann::json& e : slurm["sbatch"]) s += "#SBATCH " + e.get<std::string>() + "\n";
  return s;
}

bool isFlag(const std::string& arg, const std::string& name) { return arg == name || arg.rfind(name + "=", 0) == 0; }

std::string shardScriptText(const fs::path& dir, const nlohmann::json& m) {
  const int n = m["shards"].get<int>();
  const std::string study = m["study"].get<std::string>();
  std::vector<std::string> cmd{m["histvs"].get<std::string>(), "study", study};
  for (const nlohmann::json& a : m["args"])
    if (!isFlag(a.get<std::string>(), "--no-plots")) cmd.push_back(a.get<std::string>());
  cmd.push_back("--no-plots");
  return "#!/bin/bash\n"
         "# Written by histvs study submit. Task K of the array runs shard K of " +
         std::to_string(n) +
         " of the study\n"
         "# with the threads of its allocation; resubmitting a task (sbatch --array=K\n"
         "# this file) resumes its shard, keeping the runs it finished.\n"
         "#SBATCH --array=1-" +
         std::to_string(n) + "\n" +
         directives("histvs-" + study, m["slurm"]["cpus_per_task"].get<int>(),
                    (dir / "slurm" / "shard-%A_%a.out").string(), m["slurm"]) +
         "set -euo pipefail\n"
         "exec " +
         commandLine(cmd) + " \\\n  --shard \"${SLURM_ARRAY_TASK_ID}/" + std::to_string(n) +
         "\" --threads \"${SLURM_CPUS_PER_TASK:-1}\" \\\n  --out " + shellQuote((dir / "shards").string()) +
         "/\"${SLURM_ARRAY_TASK_ID}\"\n";
}

std::string mergeScriptText(const fs::path& dir, const nlohmann::json& m) {
  std::vector<std::string> cmd{m["histvs"].get<std::string>(), "study", "merge"};
  for (const nlohmann::json& a : m["args"])
    if (isFlag(a.get<std::string>(), "--no-plots")) cmd.push_back("--no-plots");
  cmd.push_back("--out");
  cmd.push_back(dir.string());
  return "#!/bin/bash\n"
         "# Written by histvs study submit: merges the shards into what an unsplit run\n"
         "# of the study writes, in " +
         dir.string() + ".\n" + directives("histvs-merge", 1, (dir / "slurm" / "merge-%j.out").string(), m["slurm"]) +
         "set -euo pipefail\n"
         "shards=()\n"
         "for k in $(seq 1 " +
         std::to_string(m["shards"].get<int>()) + "); do shards+=(" + shellQuote((dir / "shards").string()) +
         "/\"$k\"); done\n"
         "exec " +
         commandLine(cmd) + " \"${shards[@]}\"\n";
}

void writeScript(const fs::path& p, const std::string& text) {
  sim::writeFileAtomic(p.string(), text);
  fs::permissions(p, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec | fs::perms::others_read |
                         fs::perms::others_exec);
}

std::vector<std::string> arrayCommand(const fs::path& dir, const std::string& tasks) {
  return {"sbatch", "--parsable", "--array=" + tasks, shardScript(dir).string()};
}

std::vector<std::string> mergeCommand(const fs::path& dir, const std::string& dependency) {
  std::vector<std::string> c{"sbatch", "--parsable"};
  // A merge after a failed task could never run: let Slurm drop it rather
  // than leave it pending forever; a resubmission queues a new one.
  if (!dependency.empty()) {
    c.push_back("--dependency=" + dependency);
    c.push_back("--kill-on-invalid-dep=yes");
  }
  c.push_back(mergeScript(dir).string());
  return c;
}

// The job id sbatch --parsable prints ("12", or "12;cluster").
std::string sbatch(const std::vector<std::string>& args, const std::string& what) {
  const Output r = capture(args);
  std::string id = r.out.substr(0, r.out.find_first_of(";\n"));
  if (r.code != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    detail::fail("sbatch refused the ", what, " (exit code ", r.code, ", its message is above): ", commandLine(args));
  return id;
}

void requireSbatch() {
  if (!onPath("sbatch"))
    detail::fail(
        "sbatch is not on PATH: study submit needs a Slurm client (--dry-run prints the job scripts "
        "without one).");
}

// What a merge waits for: the tasks of `array` to succeed (when there are
// any) and the jobs in `after_any` (":12:15"), earlier tasks still queued or
// running, to end whatever their outcome.
std::string mergeDependency(const std::string& array, const std::string& after_any) {
  std::string d;
  if (!array.empty()) d = "afterok:" + array;
  if (!after_any.empty()) {
    if (!d.empty()) d += ',';
    d += "afterany";
    d += after_any;
  }
  return d;
}

void printFollowUp(const fs::path& dir, const std::string& array) {
  std::printf("follow:   histvs study status %s\n", shellQuote(dir.string()).c_str());
  std::printf("resubmit: histvs study submit --resubmit %s   (its failed or cancelled tasks)\n",
              shellQuote(dir.string()).c_str());
  std::printf("  or by hand: %s\n", commandLine(arrayCommand(dir, "K")).c_str());
  std::printf(
      "  and then:   %s\n",
      commandLine(mergeCommand(dir, mergeDependency("NEW_ARRAY_JOB", array.empty() ? "" : ":" + array))).c_str());
}

// ---- submit, resubmit, status ----

int runSubmit(const SubmitArgs& a) {
  if (a.study.empty())
    detail::fail("study submit needs a study (compare or depth, then its options) or --resubmit DIR.");
  if (a.study != "compare" && a.study != "depth")
    detail::fail("Unknown study '", a.study, "'; study submit takes compare or depth, then that study's options.");
  if (!a.tasks.empty()) detail::fail("--tasks goes with --resubmit DIR.");
  if (a.shards < 1) detail::fail("--shards must be at least 1, got ", a.shards, ".");
  if (a.cpus_per_task < 1 || a.cpus_per_task > 256)
    detail::fail("--cpus-per-task must be in 1..256, got ", a.cpus_per_task, ".");
  if (a.out.empty()) detail::fail("study submit needs --out DIR, the submission folder.");
  for (const std::string& arg : a.study_args) {
    if (isFlag(arg, "--threads"))
      detail::fail(
          "--threads is not for study submit: each task runs as many threads as its allocation has "
          "(SLURM_CPUS_PER_TASK); set --cpus-per-task.");
    if (isFlag(arg, "--shard")) detail::fail("--shard is not for study submit: --shards N splits the study.");
  }
  if (!a.dry_run) requireSbatch();
  const fs::path dir = fs::absolute(a.out).lexically_normal();
  checkFolderName(dir);
  if (fs::exists(manifestPath(dir)))
    detail::fail("'", dir.string(),
                 "' already holds a submitted study; resubmit its failed shards with "
                 "--resubmit ",
                 dir.string(), ", or choose another --out.");
  const std::string histvs = a.histvs.empty() ? fs::read_symlink("/proc/self/exe").string()
                                              : fs::absolute(a.histvs).lexically_normal().string();
  if (::access(histvs.c_str(), X_OK) != 0) detail::fail("--histvs '", histvs, "' is not an executable program.");

  // The study command itself judges the options, so that a typo fails here
  // and not in every task of the array.
  std::vector<std::string> plan_cmd{histvs, "study", a.study};
  plan_cmd.insert(plan_cmd.end(), a.study_args.begin(), a.study_args.end());
  plan_cmd.insert(plan_cmd.end(), {"--shard", "1/" + std::to_string(a.shards), "--dry-run"});
  const Output plan = capture(plan_cmd);
  if (plan.code != 0)
    detail::fail("The ", a.study,
                 " study's options are not valid (the message above says why); nothing was submitted.");
  std::size_t runs = 0;
  try {
    runs = nlohmann::json::parse(plan.out).at("runs").get<std::size_t>();
  } catch (const nlohmann::json::exception& e) {
    detail::fail("'", histvs, " study ", a.study, " --dry-run' printed no study plan (", e.what(),
                 "); is --histvs a histvs program?");
  }
  if (runs < static_cast<std::size_t>(a.shards))
    detail::fail("--shards ", a.shards, " is more than the study's number of runs (", runs,
                 "); some tasks would have nothing to do.");

  nlohmann::json m{
      {"study", a.study},
      {"args", a.study_args},
      {"shards", a.shards},
      {"runs", runs},
      {"histvs", histvs},
      {"slurm",
       {{"cpus_per_task", a.cpus_per_task}, {"partition", a.partition}, {"time", a.time}, {"sbatch", a.sbatch}}},
      {"submissions", nlohmann::json::array()}};
  const std::string all = "1-" + std::to_string(a.shards);
  if (a.dry_run) {
    std::printf("# %s\n%s\n# %s\n%s\n# would run:\n%s\n%s\n", shardScript(dir).c_str(), shardScriptText(dir, m).c_str(),
                mergeScript(dir).c_str(), mergeScriptText(dir, m).c_str(), commandLine(arrayCommand(dir, all)).c_str(),
                commandLine(mergeCommand(dir, mergeDependency("ARRAY_JOB", ""))).c_str());
    return 0;
  }
  sim::createOutputFolder("--out", (dir / "slurm").string());
  sim::createOutputFolder("--out", (dir / "shards").string());
  writeScript(shardScript(dir), shardScriptText(dir, m));
  writeScript(mergeScript(dir), mergeScriptText(dir, m));

  const std::string array = sbatch(arrayCommand(dir, all), "job array");
  // Recorded before the merge is submitted: status and --resubmit find the
  // array even if the merge submission fails.
  m["submissions"].push_back({{"tasks", all}, {"array_job", array}, {"merge_job", ""}});
  writeManifest(dir, m);
  const std::string merge = sbatch(mergeCommand(dir, mergeDependency(array, "")), "merge job");
  m["submissions"].back()["merge_job"] = merge;
  writeManifest(dir, m);
  std::printf("study %s, %zu runs in %d shards, %d CPUs per task, submitted from %s\n", a.study.c_str(), runs, a.shards,
              a.cpus_per_task, dir.c_str());
  std::printf("array job: %s\nmerge job: %s\n", array.c_str(), merge.c_str());
  printFollowUp(dir, array);
  return 0;
}

int runResubmit(const SubmitArgs& a) {
  if (!a.study.empty() || !a.study_args.empty())
    detail::fail("--resubmit DIR takes no study or study options: they are in DIR/submit.json.");
  if (a.shards != 0 || !a.out.empty()) detail::fail("--resubmit DIR takes neither --shards nor --out.");
  const fs::path dir = fs::absolute(a.resubmit).lexically_normal();
  nlohmann::json m = readManifest(dir);
  const int n = m["shards"].get<int>();
  if (!a.dry_run) requireSbatch();
  const Survey s = survey(dir, m);
  if (!s.slurm_answered)
    detail::fail(
        "squeue did not answer, so which shards are still queued or running is unknown; resubmit when "
        "it does.");

  std::vector<int> tasks;
  if (!a.tasks.empty()) {
    tasks = parseTaskList(a.tasks);
    for (int k : tasks) {
      if (k < 1 || k > n) detail::fail("--tasks: the study has shards 1..", n, ", not ", k, ".");
      const ShardStatus& sh = s.shards[static_cast<std::size_t>(k - 1)];
      if (sh.state == "pending" || sh.state == "running")
        detail::fail("Shard ", k, " is still ", sh.state, " (job ", sh.job, "); scancel ", sh.job,
                     " before resubmitting it.");
    }
  } else {
    for (int k = 1; k <= n; ++k)
      if (s.shards[static_cast<std::size_t>(k - 1)].state == "failed") tasks.push_back(k);
  }
  const bool merge_active = isActive(s.merge_slurm);
  if (tasks.empty() && (s.merged || merge_active)) {
    std::printf(s.merged ? "Nothing to resubmit: every shard is done and merged in %s.\n"
                         : "Nothing to resubmit: no shard failed, and merge job %s is queued.\n",
                s.merged ? dir.c_str() : s.merge_job.c_str());
    return 0;
  }

  // The new merge waits for the resubmitted tasks to succeed, and for the
  // earlier tasks that are still queued or running to end.
  std::set<std::string> waiting;
  for (const ShardStatus& sh : s.shards)
    if (sh.state == "pending" || sh.state == "running") waiting.insert(sh.job.substr(0, sh.job.find('_')));
  std::string after_any;
  for (const std::string& j : waiting) after_any += ":" + j;
  const std::string list = formatTaskList(tasks);
  if (a.dry_run) {
    if (!tasks.empty()) std::printf("%s\n", commandLine(arrayCommand(dir, list)).c_str());
    std::printf(
        "%s\n",
        commandLine(mergeCommand(dir, mergeDependency(tasks.empty() ? "" : "NEW_ARRAY_JOB", after_any))).c_str());
    return 0;
  }
  // An earlier merge still queued would wait on tasks that failed: it never
  // runs, so it goes before the new one comes.
  if (merge_active && onPath("scancel")) (void)capture({"scancel", s.merge_job});

  std::string array;
  if (!tasks.empty()) {
    array = sbatch(arrayCommand(dir, list), "job array");
    m["submissions"].push_back({{"tasks", list}, {"array_job", array}, {"merge_job", ""}});
    writeManifest(dir, m);
  }
  const std::string merge = sbatch(mergeCommand(dir, mergeDependency(array, after_any)), "merge job");
  if (tasks.empty())
    m["submissions"].push_back({{"tasks", ""}, {"array_job", ""}, {"merge_job", merge}});
  else
    m["submissions"].back()["merge_job"] = merge;
  writeManifest(dir, m);
  if (tasks.empty())
    std::printf("resubmitted no shard (none failed)\n");
  else
    std::printf("resubmitted shards %s of %d\narray job: %s\n", list.c_str(), n, array.c_str());
  std::printf("merge job: %s\n", merge.c_str());
  printFollowUp(dir, array);
  return 0;
}

int runStatus(const std::string& folder) {
  const fs::path dir = fs::absolute(folder).lexically_normal();
  const nlohmann::json m = readManifest(dir);
  const Survey s = survey(dir, m);
  std::printf("study %s, %zu runs in %d shards, in %s\n", m["study"].get<std::string>().c_str(),
              m["runs"].get<std::size_t>(), m["shards"].get<int>(), dir.c_str());
  std::printf("%6s %6s %6s  %-8s %s\n", "shard", "runs", "logged", "state", "slurm");
  std::map<std::string, int> counts;
  for (std::size_t i = 0; i < s.shards.size(); ++i) {
    const ShardStatus& sh = s.shards[i];
    ++counts[sh.state];
    std::printf("%6zu %6zu %6zu  %-8s %s%s%s\n", i + 1, sh.runs, sh.logged, sh.state.c_str(), sh.job.c_str(),
                sh.slurm.empty() ? "" : " ", sh.slurm.c_str());
  }
  std::printf("merge: %s", s.merged ? "done" : "not merged");
  if (!s.merge_job.empty())
    std::printf(" (job %s%s%s)", s.merge_job.c_str(), s.merge_slurm.empty() ? "" : " ", s.merge_slurm.c_str());
  std::printf("\n%d of %zu shards done", counts["done"], s.shards.size());
  for (const char* st : {"pending", "running", "failed", "unknown"})
    if (counts[st]) std::printf(", %d %s", counts[st], st);
  std::printf("\n");
  if (!s.slurm_answered) std::printf("(squeue did not answer: Slurm states are missing or from sacct only)\n");
  if (counts["failed"])
    std::printf("resubmit the failed shards: histvs study submit --resubmit %s\n", shellQuote(dir.string()).c_str());
  return s.merged ? 0 : 1;
}

}  // namespace

std::vector<int> parseTaskList(const std::string& text) {
  std::string t = text;
  if (t.size() >= 2 && t.front() == '[' && t.back() == ']') t = t.substr(1, t.size() - 2);
  t = t.substr(0, t.find('%'));
  std::set<int> out;
  std::stringstream parts(t);
  std::string part;
  const auto bad = [&text] { detail::fail("Expected a task list such as 1-3,7, got '", text, "'."); };
  const auto number = [&](const std::string& s) {
    if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) bad();
    return std::stoi(s);
  };
  while (std::getline(parts, part, ',')) {
    const std::size_t dash = part.find('-');
    const int lo = number(part.substr(0, dash));
    const int hi = dash == std::string::npos ? lo : number(part.substr(dash + 1));
    if (hi < lo || hi - lo > 1000000) bad();
    for (int k = lo; k <= hi; ++k) out.insert(k);
  }
  if (out.empty()) bad();
  return {out.begin(), out.end()};
}

std::string formatTaskList(const std::vector<int>& tasks) {
  std::string s;
  for (std::size_t i = 0; i < tasks.size();) {
    std::size_t j = i;
    while (j + 1 < tasks.size() && tasks[j + 1] == tasks[j] + 1) ++j;
    if (!s.empty()) s += ',';
    s += std::to_string(tasks[i]);
    if (j > i) s += "-" + std::to_string(tasks[j]);
    i = j + 1;
  }
  return s;
}

std::map<std::string, std::string> parseJobStates(const std::string& text) {
  std::map<std::string, std::string> out;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const std::size_t bar = line.find('|');
    if (bar == std::string::npos) continue;
    std::string id = line.substr(0, bar);
    id.erase(0, id.find_first_not_of(' '));
    std::string state = line.substr(bar + 1);
    state.erase(0, state.find_first_not_of(' '));
    state = state.substr(0, state.find_first_of(" |\r"));
    if (id.empty() || state.empty() || id.find('.') != std::string::npos) continue;
    const std::size_t under = id.find('_');
    if (under != std::string::npos && id.size() > under + 1 && id[under + 1] == '[') {
      try {
        for (int k : parseTaskList(id.substr(under + 1))) out[id.substr(0, under) + "_" + std::to_string(k)] = state;
      } catch (const InvalidArgument&) {
        // A range this parser does not know says nothing about our tasks.
      }
      continue;
    }
    out[id] = state;
  }
  return out;
}

void addSubmitCommands(CLI::App& study, Run& run) {
  auto a = std::make_shared<SubmitArgs>();
  CLI::App* s =
      study.add_subcommand("submit", "Run a study on Slurm: one job array (a shard per task) and a merge job after it");
  s->footer(
      "Usage: histvs study submit compare|depth [that study's options] --shards N --out DIR [Slurm options]\n"
      "       histvs study submit --resubmit DIR [--tasks LIST]\n"
      "The study's options are those of histvs study compare or depth, less --threads (each task uses its\n"
      "allocation's CPUs), --shard and --out. DIR receives submit.json, slurm/ (job scripts and logs),\n"
      "shards/K, and once the merge job ran, the files an unsplit run writes.");
  s->add_option("study", a->study, "compare or depth, followed by that study's options");
  s->add_option("--shards", a->shards, "Array tasks: the study is split into this many shards");
  s->add_option("--out", a->out, "Submission folder; the merged results end up in it");
  s->add_option("--cpus-per-task", a->cpus_per_task, "CPUs per task, and so threads per shard")->capture_default_str();
  s->add_option("--partition", a->partition, "Slurm partition for both jobs");
  s->add_option("--time", a->time, "Time limit of each task (Slurm's --time)");
  // One value per --sbatch, so that it never swallows the study's name.
  s->add_option("--sbatch", a->sbatch,
                "Another #SBATCH option for both jobs, e.g. --sbatch=--account=proj (repeatable)")
      ->allow_extra_args(false);
  s->add_option("--histvs", a->histvs,
                "The histvs program the jobs run (default: this one); the compute nodes must reach it");
  s->add_option("--resubmit", a->resubmit,
                "Submission folder whose failed or cancelled shards to submit again, with a new merge job");
  s->add_option("--tasks", a->tasks, "With --resubmit: these shards (e.g. 2,5-7) instead of the failed ones");
  s->add_flag("--dry-run", a->dry_run, "Validate and print the job scripts and sbatch lines, submit nothing");
  // The study's own options pass through untouched; the study command judges them.
  s->allow_extras();
  s->callback([&run, a, s] {
    a->study_args = s->remaining();
    run = [a] { return a->resubmit.empty() ? runSubmit(*a) : runResubmit(*a); };
  });

  auto dir = std::make_shared<std::string>();
  CLI::App* st = study.add_subcommand(
      "status", "Done, pending, running and failed shards of a submitted study (exit 0 once merged)");
  st->add_option("dir", *dir, "Submission folder (the --out of study submit)")->required();
  st->callback([&run, dir] { run = [dir] { return runStatus(*dir); }; });
}

}  // namespace histvs::cli
