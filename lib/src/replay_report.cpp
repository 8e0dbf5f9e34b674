#include "histvs/report.hpp"

#include <cstdio>
#include <map>

namespace histvs {

namespace {

nlohmann::json orNull(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

// Nine significant digits, as the trajectories and the studies' rows.
std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", x);
  return buf;
}

std::string cell(const std::optional<double>& v) { return v ? number(*v) : std::string(); }

}  // namespace

nlohmann::json toJson(const ReplayResult& r) {
  std::map<std::string, int> statuses;
  nlohmann::json events = nlohmann::json::array();
  for (const ReplayRecord& rec : r.records) {
    ++statuses[toString(rec.step.status)];
    if (rec.step.status != ServoStatus::running)
      events.push_back({{"frame", rec.frame},
                        {"number", rec.number},
                        {"status", toString(rec.step.status)},
                        {"message", rec.step.message}});
  }
  nlohmann::json j{{"method", r.method},
                   {"constant_z_m", r.constant_z},
                   {"frames", r.records.size()},
                   {"restarts", r.restarts},
                   {"ended_early", r.ended_early},
                   {"statuses", statuses},
                   {"events", events}};
  j["goal_angle"] = {{"frames", r.angleCount()},
                     {"median_deg", orNull(r.medianAngleDeg())},
                     {"below_90_deg", r.anglesBelow90()}};
  j["predicted_change"] = {{"frames", r.changeCount()},
                           {"correlation", orNull(r.changeCorrelation())},
                           {"signs_agree", r.changeSignsAgree()}};
  return j;
}

std::string replayCsv(const ReplayResult& r) {
  std::string s =
      "frame,number,status,stage,iteration,restarted,feature_error,vx,vy,vz,wx,wy,wz,goal_translation_m,goal_rotation_deg,"
      "angle_deg,translation_angle_deg,rotation_angle_deg,predicted_change,measured_change\n";
  auto field = [&s](const std::string& text) {
    s += ',';
    s += text;
  };
  for (const ReplayRecord& rec : r.records) {
    const ServoStep& st = rec.step;
    s += std::to_string(rec.frame);
    field(std::to_string(rec.number));
    field(toString(st.status));
    field(std::to_string(st.stage));
    field(std::to_string(st.iteration));
    field(rec.restarted ? "1" : "0");
    field(number(st.feature_error));
    for (int i = 0; i < 6; ++i) field(number(st.velocity(i)));
    field(rec.to_goal ? number(rec.to_goal->translation_m) : std::string());
    field(rec.to_goal ? number(rec.to_goal->rotation_deg) : std::string());
    for (const std::optional<double>* v : {&rec.angle_deg, &rec.translation_angle_deg, &rec.rotation_angle_deg,
                                           &rec.predicted_change, &rec.measured_change})
      field(cell(*v));
    s += '\n';
  }
  return s;
}

}  // namespace histvs
