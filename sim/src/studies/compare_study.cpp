#include "histvs_sim/studies/compare_study.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "histvs/error.hpp"
#include "histvs/method_file.hpp"
#include "histvs/report.hpp"
#include "histvs_sim/plant/conditions.hpp"
#include "histvs_sim/scenarios/scenario_run.hpp"
#include "histvs_sim/studies/servo_run_row.hpp"

namespace histvs::sim {

namespace {

// A name listed twice would run each of its draws twice and count them twice
// in the summary, which groups rows by name.
void listedOnce(const char* option, const std::vector<std::string>& items) {
  for (auto it = items.begin(); it != items.end(); ++it)
    if (std::find(items.begin(), it, *it) != it) detail::fail(option, " lists '", *it, "' twice; give each once.");
}

}  // namespace

void CompareOptions::validate() const {
  if (draws < 1 || draws > 1000000) detail::fail("--draws must be in 1..1000000, got ", draws, ".");
  if (!(std::isfinite(max_translation_m) && max_translation_m >= 0))
    detail::fail("--max-translation must be finite and non-negative, got ", max_translation_m, ".");
  if (!(std::isfinite(max_rotation_deg) && max_rotation_deg >= 0 && max_rotation_deg < 90))
    detail::fail("--max-rotation must be in [0, 90) degrees, got ", max_rotation_deg, ".");
  if (max_iterations < 1) detail::fail("--max-iterations must be at least 1, got ", max_iterations, ".");
  if (!(std::isfinite(workspace_radius_m) && workspace_radius_m >= 0))
    detail::fail("--workspace-radius must be finite and non-negative (metres; 0: no limit), got ",
                 workspace_radius_m, ".");
  if (roll_search < 0 || roll_search > 16)
    detail::fail("--roll-search must be in 0..16 (0: never), got ", roll_search, ".");
  for (const std::string& m : methods)
    if (!colour && needsColour(histvs::method(m)))
      detail::fail("Method ", m, " reads colour planes and the study's camera is grey: add --colour, or leave ", m,
                   " out of --methods.");
  for (const Method& m : custom_methods) {
    m.validate();
    if (!colour && needsColour(m))
      detail::fail("Method ", m.name, " (--method-file) reads colour planes and the study's camera is grey: add "
                   "--colour.");
    const std::vector<std::string> named = methodNames();
    if (m.name.empty() || std::find(named.begin(), named.end(), m.name) != named.end())
      detail::fail("A method file's method is named '", m.name, "', which a named method has: the study's rows are "
                   "grouped by name, so name it otherwise (the file's stem is its name).");
  }
  listedOnce("--methods", methods);
  if (!custom_methods.empty()) listedOnce("--methods and --method-file", studyMethodNames(*this));
  if (conditions.empty()) detail::fail("--conditions must name at least one condition.");
  std::vector<std::string> canonical;  // "lighting+occlusion" and "occlusion+lighting" are one condition
  for (const std::string& c : conditions) canonical.push_back(canonicalCondition(c));
  listedOnce("--conditions", canonical);
  if (offset_frame != "camera" && offset_frame != "object")
    detail::fail("--offset-frame must be camera or object, got '", offset_frame, "'.");
  if (draws_kind != "ball" && draws_kind != "look-at")
    detail::fail("--draws-kind must be ball or look-at, got '", draws_kind, "'.");
  if (!(std::isfinite(max_roll_deg) && max_roll_deg >= 0 && max_roll_deg <= 180))
    detail::fail("--max-roll must be in [0, 180] degrees, got ", max_roll_deg, ".");
  if (draws_kind == "ball" && max_roll_deg != 0)
    detail::fail("--max-roll ", max_roll_deg, " applies to look-at draws: add --draws-kind look-at.");
  if (draws_kind == "look-at" && offset_frame != "camera")
    detail::fail("--offset-frame ", offset_frame, " applies to ball draws; look-at draws place the camera themselves.");
  if (scales.empty()) detail::fail("--scales must give at least one offset scale.");
  for (double k : scales) {
    if (draws_kind == "ball" && !(std::isfinite(k) && k > 0 && k * max_rotation_deg < 90))
      detail::fail("--scales must be positive and keep the rotation below 90 deg, got ", k, ".");
    // The box's depth is +-k d / 4: below 4 the camera stays in front of the scene.
    if (draws_kind == "look-at" && !(std::isfinite(k) && k > 0 && k < 4))
      detail::fail("--scales of look-at draws must be in (0, 4), which keeps the camera in front of the scene, got ",
                   k, ".");
  }
  std::vector<std::string> scale_names;  // as the rows and the summary spell them
  for (double k : scales) scale_names.push_back(csvNumber(k));
  listedOnce("--scales", scale_names);
  overrides.validate();
  Scenario probe_scene = sim::scenario(scenario);
  overrides.applyTo(probe_scene.scene);
  probe_scene.scene.validate();
  robot.validate();
}

std::vector<std::string> studyMethodNames(const CompareOptions& o) {
  std::vector<std::string> names =
      o.methods.empty() && o.custom_methods.empty() ? defaultMethods(o.colour) : o.methods;
  for (const Method& m : o.custom_methods) names.push_back(m.name);
  return names;
}

std::vector<std::string> defaultMethods(bool colour) {
  std::vector<std::string> out;
  for (const std::string& m : methodNames())
    if (colour || !needsColour(histvs::method(m))) out.push_back(m);
  return out;
}

nlohmann::json toJson(const CompareOptions& o) {
  nlohmann::json j{{"study", "compare"},
          {"scenario", o.scenario},
          {"draws", o.draws},
          {"seed", o.seed},
          {"max_translation_m", o.max_translation_m},
          {"max_rotation_deg", o.max_rotation_deg},
          {"max_iterations", o.max_iterations},
          {"methods", o.methods},
          {"conditions", o.conditions},
          {"scales", o.scales},
          {"offset_frame", o.offset_frame},
          {"draws_kind", o.draws_kind},
          {"max_roll_deg", o.max_roll_deg},
          {"colour", o.colour},
          {"robot", toJson(o.robot)}};
  // Only when there are some, so that the study.json of a study without
  // them is what it always was (a resumed study compares it whole).
  if (o.workspace_radius_m > 0) j["workspace_radius_m"] = o.workspace_radius_m;
  if (o.roll_search != RollSearchRule{}.tries) j["roll_search"] = o.roll_search;
  if (!o.custom_methods.empty()) {
    nlohmann::json custom = nlohmann::json::array();
    for (const Method& m : o.custom_methods) custom.push_back(toJson(m));
    j["custom_methods"] = custom;
  }
  addTo(j, o.overrides);
  return j;
}

CompareOptions compareOptionsFromJson(const nlohmann::json& j) {
  CompareOptions o;
  try {
    o.scenario = j.at("scenario");
    o.draws = j.at("draws");
    o.seed = j.at("seed");
    o.max_translation_m = j.at("max_translation_m");
    o.max_rotation_deg = j.at("max_rotation_deg");
    o.max_iterations = j.at("max_iterations");
    o.workspace_radius_m = j.value("workspace_radius_m", 0.0);
    o.roll_search = j.value("roll_search", RollSearchRule{}.tries);
    o.methods = j.at("methods").get<std::vector<std::string>>();
    o.conditions = j.at("conditions").get<std::vector<std::string>>();
    o.scales = j.at("scales").get<std::vector<double>>();
    o.offset_frame = j.at("offset_frame");
    // Studies written before look-at draws drew in a ball.
    o.draws_kind = j.value("draws_kind", std::string("ball"));
    o.max_roll_deg = j.value("max_roll_deg", 0.0);
    // Studies written before colour scenes existed are grey.
    o.colour = j.value("colour", false);
    // Studies written before the robot model ran an ideal robot.
    if (j.contains("robot")) o.robot = robotSetupFromJson(j.at("robot"));
    if (j.contains("custom_methods"))
      for (const nlohmann::json& m : j.at("custom_methods")) o.custom_methods.push_back(methodFromJson(m));
    o.overrides = sceneOverridesFromJson(j);
  } catch (const nlohmann::json::exception& e) {
    detail::fail("The compare study's description is incomplete or malformed: ", e.what());
  }
  return o;
}

Vector6d initialOffset(const Vector6d& draw, const std::string& offset_frame, double distance_m) {
  if (offset_frame == "camera") return draw;
  Vector6d desired;
  desired << 0, 0, distance_m, 0, 0, 0;
  const Pose cdMo = poseFromVector(desired);
  Pose cMo = poseFromVector(draw);
  cMo.translation() += cdMo.translation();
  return vectorFromPose(cdMo * cMo.inverse());
}

std::vector<StudyJob> compareJobs(const CompareOptions& o) {
  o.validate();
  const std::vector<std::string> methods = studyMethodNames(o);
  // Each method built once and shared by its jobs (a study holds draws x
  // conditions x scales of them): the named ones, then the user's.
  const std::size_t named_count = methods.size() - o.custom_methods.size();
  std::vector<std::shared_ptr<const Method>> resolved;
  for (std::size_t i = 0; i < methods.size(); ++i)
    resolved.push_back(std::make_shared<const Method>(i < named_count ? histvs::method(methods[i])
                                                                      : o.custom_methods[i - named_count]));
  Scenario base = scenario(o.scenario);
  o.overrides.applyTo(base.scene);
  const int m_count = static_cast<int>(methods.size()), c_count = static_cast<int>(o.conditions.size());
  std::vector<StudyJob> jobs;
  // Ids run over methods fastest, then draws, conditions and scales, so a
  // study with one condition and one scale keeps the ids it always had.
  for (int si = 0; si < static_cast<int>(o.scales.size()); ++si)
    for (int ci = 0; ci < c_count; ++ci)
      for (int d = 0; d < o.draws; ++d)
        for (int mi = 0; mi < m_count; ++mi) {
          const int id = ((si * c_count + ci) * o.draws + d) * m_count + mi;
          const std::string name = methods[static_cast<std::size_t>(mi)];
          const std::shared_ptr<const Method> chosen = resolved[static_cast<std::size_t>(mi)];
          const std::string condition = o.conditions[static_cast<std::size_t>(ci)];
          const double scale = o.scales[static_cast<std::size_t>(si)];
          // The draw's initial camera: it does not depend on the method or the condition.
          const double distance_m = base.scene.distance_m;
          const bool look_at = o.draws_kind == "look-at";
          const LookAtDraw drawn = look_at ? drawLookAt(o.seed, d, distance_m, scale, o.max_roll_deg) : LookAtDraw{};
          const Vector6d init =
              look_at ? lookAtOffset(drawn, distance_m)
                      : initialOffset(drawOffset(o.seed, d, scale * o.max_translation_m, scale * o.max_rotation_deg),
                                      o.offset_frame, distance_m);
          // The run's scenario, and the columns its row adds to the servo's.
          const auto setUp = [=] {
            Scenario s = base;
            s.scene.colour = s.scene.colour || o.colour;
            s.method = *chosen;
            applyCondition(s, condition);
            s.init = init;
            s.stop.max_iterations = o.max_iterations;
            s.stop.workspace_radius = o.workspace_radius_m;
            s.stop.roll_search.tries = o.roll_search;
            s.robot = o.robot;
            s.scene.raycast.threads = 1;  // the study's threads are the runs
            return s;
          };
          const auto withStudyColumns = [=](StudyRow row) {
            row.push_back({"condition", condition});
            row.push_back({"scale", csvNumber(scale)});
            if (look_at)
              row.insert(row.end(), {{"start_x_m", csvNumber(drawn.position_m.x())},
                                     {"start_y_m", csvNumber(drawn.position_m.y())},
                                     {"start_z_m", csvNumber(drawn.position_m.z())},
                                     {"look_at_x_m", csvNumber(drawn.look_at_m.x())},
                                     {"look_at_y_m", csvNumber(drawn.look_at_m.y())},
                                     {"roll_deg", csvNumber(drawn.roll_deg)}});
            return row;
          };
          jobs.push_back({id,
                          [=] {
                            const Scenario s = setUp();
                            return withStudyColumns(servoRunRow(id, d, name, s, runScenario(s)));
                          },
                          withStudyColumns(servoRunKey(id, d, name)),
                          [=] { return withStudyColumns(failedServoRunRow(id, d, name, setUp())); }});
        }
  return jobs;
}

nlohmann::json compareSummary(const std::vector<StudyRow>& rows, const CompareOptions& o) {
  const nlohmann::json methods = successByGroup(rows, "method");
  std::map<std::string, std::map<std::string, std::vector<StudyRow>>> split;
  for (const StudyRow& r : rows) split[field(r, "condition")][field(r, "scale")].push_back(r);
  nlohmann::json by_condition = nlohmann::json::object();
  for (const auto& [condition, scales] : split)
    for (const auto& [scale, rs] : scales) by_condition[condition][scale] = successByGroup(rs, "method");
  // The study's definition, its method names replaced by their results.
  nlohmann::json j = toJson(o);
  j["success"] = "final error below 1 mm and 0.1 deg";
  j["precise"] = "final error below 0.1 mm and 0.01 deg";
  j["methods"] = methods;
  j["by_condition"] = by_condition;
  return j;
}

}  // namespace histvs::sim
