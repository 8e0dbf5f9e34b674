#include "histvs/report.hpp"

#include <cmath>
#include <cstdio>

#include "option_fields.hpp"

namespace histvs {

namespace {

// One struct's fields (option_fields.hpp) as a JSON object.
template <class T>
nlohmann::json written(const T& o) {
  fields::JsonWriter w;
  fields::of(w, o);
  return w.take();
}

}  // namespace

nlohmann::json toJson(const DepthEdgeOptions& o) {
  return written(o);
}

nlohmann::json toJson(const HistogramServoOptions& o) {
  return written(o);
}

nlohmann::json toJson(const PhotometricServoOptions& o) {
  return written(o);
}

nlohmann::json toJson(const ZnccServoOptions& o) {
  return written(o);
}

nlohmann::json toJson(const OrientationServoOptions& o) {
  return written(o);
}

nlohmann::json toJson(const MutualInformationServoOptions& o) {
  return written(o);
}

nlohmann::json toJson(const ColourServoOptions& o) {
  return written(o);
}

nlohmann::json toJson(const Stage& s) {
  nlohmann::json j;
  if (const auto* c = std::get_if<CombinedServoOptions>(&s.options)) {
    // Each part as a whole stage of its kind, with the combined stage's law.
    nlohmann::json parts = nlohmann::json::array();
    for (const FeatureOptions& f : c->features) {
      Stage part = std::visit([](const auto& o) { return Stage{o}; }, f);
      part.control = s.control;
      parts.push_back(toJson(part));
    }
    j = written(*c);
    j["features"] = parts;
  } else {
    j = std::visit(
        [](const auto& o) -> nlohmann::json {
          if constexpr (std::is_same_v<std::decay_t<decltype(o)>, CombinedServoOptions>)
            return nullptr;  // taken above
          else
            return toJson(o);
        },
        s.options);
  }
  j["kind"] = toString(s.kind());
  j["name"] = s.name();
  j.update(written(s.preprocessing));
  if (s.control) j["control"] = toJson(*s.control);
  return j;
}

nlohmann::json toJson(const ControlOptions& o) {
  return written(o);
}

nlohmann::json toJson(const SwitchRule& r) {
  return written(r);
}

nlohmann::json toJson(const Method& m) {
  nlohmann::json stages = nlohmann::json::array();
  for (const Stage& s : m.stages) stages.push_back(toJson(s));
  return {{"name", m.name}, {"stages", stages}, {"control", toJson(m.control)}, {"switch", toJson(m.switch_rule)}};
}

nlohmann::json toJson(const StopRules& r) {
  return {{"max_iterations", r.max_iterations},
          {"feature_error", r.feature_error},
          {"velocity", r.velocity},
          {"velocity_patience", r.velocity_patience},
          {"stall_iterations", r.stall_iterations},
          {"stall_ratio", r.stall_ratio},
          {"lost_untextured", r.lost_untextured},
          {"texture_tile", r.texture.tile},
          {"texture_max_range", r.texture.max_range},
          {"lost_rising_iterations", r.lost_rising_iterations},
          {"lost_rising_ratio", r.lost_rising_ratio},
          {"workspace_radius_m", r.workspace_radius},
          {"oscillation",
           {{"window", r.oscillation.window},
            {"correlation", r.oscillation.correlation},
            {"amplitude", r.oscillation.amplitude},
            {"max_reductions", r.oscillation.max_reductions}}},
          {"roll_search",
           {{"tries", r.roll_search.tries}, {"step_deg", r.roll_search.step_deg}, {"ratio", r.roll_search.ratio},
            {"sharpness", r.roll_search.sharpness},
            {"half_turn_progress", r.roll_search.half_turn_progress}}}};
}

nlohmann::json toJson(const LoopOptions& o) {
  return {{"dt", o.dt},
          {"success_translation_m", o.success.translation_m},
          {"success_rotation_deg", o.success.rotation_deg}};
}

namespace {

// A bound per component; null where there is none (+inf).
nlohmann::json bounds(const Vector6d& b) {
  nlohmann::json j = nlohmann::json::array();
  for (int i = 0; i < 6; ++i) j.push_back(std::isfinite(b(i)) ? nlohmann::json(b(i)) : nlohmann::json(nullptr));
  return j;
}

}  // namespace

nlohmann::json toJson(const VelocityLimits& l) {
  return {{"velocity", bounds(l.velocity)}, {"acceleration", bounds(l.acceleration)}};
}

nlohmann::json toJson(const RobotModel& r) {
  return {{"period_s", r.period_s}, {"delay_frames", r.delay_frames}, {"limits", toJson(r.limits)}};
}

nlohmann::json toJson(const Servo& s) {
  nlohmann::json j;
  if (s.method()) {
    j["method"] = toJson(*s.method());
  } else {
    nlohmann::json stages = nlohmann::json::array();
    for (int k = 0; k < s.stageCount(); ++k) stages.push_back(s.stageName(k));
    j["method"] = {
        {"name", s.name()}, {"stages", stages}, {"control", toJson(s.control(0))}, {"switch", toJson(s.switchRule())}};
  }
  j["stop"] = toJson(s.stopRules());
  j["robot"] = toJson(s.robot());
  j["stage"] = s.stage();
  j["iteration"] = s.iteration();
  j["status"] = toString(s.status());
  j["message"] = s.message();
  j["switch_iterations"] = s.switchIterations();
  return j;
}

nlohmann::json toJson(const ServoSummary& s) {
  return {{"success", s.success},
          {"termination", toString(s.termination)},
          {"message", s.message},
          {"iterations", s.iterations},
          {"switch_iterations", s.switch_iterations},
          {"pose_known", s.pose_known},
          {"initial_translation_error_m", s.initial_error.translation_m},
          {"initial_rotation_error_deg", s.initial_error.rotation_deg},
          {"final_translation_error_m", s.final_error.translation_m},
          {"final_rotation_error_deg", s.final_error.rotation_deg},
          {"mean_step_ms", s.mean_step_ms},
          {"wall_time_s", s.wall_time_s}};
}

std::string trajectoryCsv(const ServoSummary& s) {
  std::string out =
      "iteration,time_s,vx,vy,vz,wx,wy,wz,feature_error,translation_error_m,rotation_error_deg,step_ms,stage,"
      "status\n";
  char line[512];
  for (const IterationRecord& r : s.records) {
    std::snprintf(line, sizeof line, "%d,%.4f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.4f,%d,%s\n", r.iteration,
                  r.time_s, r.velocity(0), r.velocity(1), r.velocity(2), r.velocity(3), r.velocity(4), r.velocity(5),
                  r.feature_error, r.translation_error_m, r.rotation_error_deg, r.step_ms, r.stage,
                  toString(r.status).c_str());
    out += line;
  }
  return out;
}

}  // namespace histvs
