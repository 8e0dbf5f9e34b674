#pragma once
// The columns every closed-loop study writes for one run, and the per-group
// figures its summary gives. Success is the criterion: the true pose
// error, which the simulator knows, below 1 mm and 0.1 deg at the end;
// precise is ten times tighter.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "histvs_sim/scenarios/scenario_run.hpp"
#include "histvs_sim/studies/study_runner.hpp"

namespace histvs::sim {

// run, draw, method, the initial offset (tx..rz and its size), success,
// precise, iterations, switch_iteration, final errors, stop_reason, the
// camera centre's path length (travel_m) and its farthest from the start
// (reach_m).
StudyRow servoRunRow(int id, int draw, const std::string& method, const Scenario& s, const ScenarioRun& run);
// The same columns for a run that threw (StudyJob::failed): its initial
// offset, success and precise 0, stop_reason "error", and empty cells for
// what it never reached (iterations, switch_iteration, final errors).
StudyRow failedServoRunRow(int id, int draw, const std::string& method, const Scenario& s);
// The columns of those rows that say which run it is (StudyJob::key): run,
// draw, method.
StudyRow servoRunKey(int id, int draw, const std::string& method);

// A number as the CSV files write it (9 significant digits).
std::string csvNumber(double v);

// For each value of column `key`, in sorted order: runs, success, precise,
// their rates and the median iterations of the successes.
nlohmann::json successByGroup(const std::vector<StudyRow>& rows, const std::string& key);

}  // namespace histvs::sim
