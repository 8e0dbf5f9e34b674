#include "histvs_sim/studies/servo_run_row.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "histvs/names.hpp"

namespace histvs::sim {

std::string csvNumber(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.9g", v);
  return b;
}

namespace {

constexpr double kDeg = M_PI / 180.0;

// run, draw, method and the initial offset: what a row holds before its run.
StudyRow initialColumns(int id, int draw, const std::string& method, const Scenario& s, const PoseError& offset) {
  return StudyRow{{"run", std::to_string(id)},
                  {"draw", std::to_string(draw)},
                  {"method", method},
                  {"tx_m", csvNumber(s.init(0))},
                  {"ty_m", csvNumber(s.init(1))},
                  {"tz_m", csvNumber(s.init(2))},
                  {"rx_deg", csvNumber(s.init(3) / kDeg)},
                  {"ry_deg", csvNumber(s.init(4) / kDeg)},
                  {"rz_deg", csvNumber(s.init(5) / kDeg)},
                  {"offset_translation_m", csvNumber(offset.translation_m)},
                  {"offset_rotation_deg", csvNumber(offset.rotation_deg)}};
}

}  // namespace

StudyRow servoRunKey(int id, int draw, const std::string& method) {
  return StudyRow{{"run", std::to_string(id)}, {"draw", std::to_string(draw)}, {"method", method}};
}

StudyRow servoRunRow(int id, int draw, const std::string& method, const Scenario& s, const ScenarioRun& run) {
  const ServoSummary& r = run.summary;
  const bool success = r.final_error.translation_m < 1e-3 && r.final_error.rotation_deg < 0.1;
  const bool precise = r.final_error.translation_m < 1e-4 && r.final_error.rotation_deg < 0.01;
  const int sw = r.switch_iterations.empty() ? -1 : r.switch_iterations.front();
  StudyRow row = initialColumns(id, draw, method, s, r.initial_error);
  row.insert(row.end(), {{"success", success ? "1" : "0"},
                         {"precise", precise ? "1" : "0"},
                         {"iterations", std::to_string(r.iterations)},
                         {"switch_iteration", std::to_string(sw)},
                         {"final_translation_m", csvNumber(r.final_error.translation_m)},
                         {"final_rotation_deg", csvNumber(r.final_error.rotation_deg)},
                         {"stop_reason", toString(r.termination)},
                         {"travel_m", csvNumber(run.travel_m)},
                         {"reach_m", csvNumber(run.reach_m)}});
  return row;
}

StudyRow failedServoRunRow(int id, int draw, const std::string& method, const Scenario& s) {
  StudyRow row = initialColumns(id, draw, method, s, poseError(poseFromVector(s.init)));
  row.insert(row.end(), {{"success", "0"},
                         {"precise", "0"},
                         {"iterations", ""},
                         {"switch_iteration", ""},
                         {"final_translation_m", ""},
                         {"final_rotation_deg", ""},
                         {"stop_reason", "error"},
                         {"travel_m", ""},
                         {"reach_m", ""}});
  return row;
}

nlohmann::json successByGroup(const std::vector<StudyRow>& rows, const std::string& key) {
  struct Acc {
    int runs = 0, success = 0, precise = 0;
    std::vector<int> iterations;
  };
  std::map<std::string, Acc> acc;
  for (const StudyRow& r : rows) {
    Acc& a = acc[field(r, key)];
    ++a.runs;
    if (field(r, "success") == "1") {
      ++a.success;
      a.iterations.push_back(std::stoi(field(r, "iterations")));
    }
    if (field(r, "precise") == "1") ++a.precise;
  }
  nlohmann::json out = nlohmann::json::object();
  for (auto& [name, a] : acc) {
    std::sort(a.iterations.begin(), a.iterations.end());
    out[name] = {{"draws", a.runs},
                 {"success", a.success},
                 {"precise", a.precise},
                 {"success_rate", a.runs ? static_cast<double>(a.success) / a.runs : 0.0},
                 {"precise_rate", a.runs ? static_cast<double>(a.precise) / a.runs : 0.0},
                 {"median_iterations_of_successes",
                  a.iterations.empty() ? nlohmann::json(nullptr) : nlohmann::json(a.iterations[a.iterations.size() / 2])}};
  }
  return out;
}

}  // namespace histvs::sim
