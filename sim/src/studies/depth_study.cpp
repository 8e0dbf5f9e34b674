#include "histvs_sim/studies/depth_study.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>

#include "histvs/error.hpp"
#include "histvs_sim/raycast/occlusion_scenes.hpp"
#include "histvs_sim/raycast/raycast_renderer.hpp"
#include "histvs_sim/raycast/scene_loader.hpp"
#include "histvs_sim/raycast/scene_presets.hpp"
#include "histvs_sim/scenarios/scenario_run.hpp"
#include "histvs_sim/studies/compare_study.hpp"
#include "histvs_sim/studies/servo_run_row.hpp"

namespace histvs::sim {

namespace {

struct SceneCase {
  std::string name, kind;
  double nonplanarity;
  std::shared_ptr<const RaycastScene> scene;
  double distance_m;  // desired camera to the scene's origin, and the constant Z
};

// A value listed twice would run its scenes or its runs twice, and the
// summary, which groups rows by name, would count them twice.
void listedOnce(const char* option, const std::vector<std::string>& items) {
  for (auto it = items.begin(); it != items.end(); ++it)
    if (std::find(items.begin(), it, *it) != it) detail::fail(option, " lists '", *it, "' twice; give each once.");
}

// Ratios as the scene names spell them.
std::vector<std::string> spelled(const std::vector<double>& ratios) {
  std::vector<std::string> out;
  for (double r : ratios) out.push_back(csvNumber(r));
  return out;
}

bool has(const DepthStudyOptions& o, const std::string& family) {
  return o.overrides.scene.empty() && std::find(o.families.begin(), o.families.end(), family) != o.families.end();
}

// The study's texture in place of the default one, on every surface that
// has the default one (the families' planes and walls; their objects keep
// their procedural textures).
SceneDescription retextured(SceneDescription d, const DepthStudyOptions& o) {
  if (o.overrides.texture.empty()) return d;
  const TextureSpec standard = defaultTextureSpec();
  for (Surface& s : d.surfaces)
    if (s.texture.kind == standard.kind && s.texture.path == standard.path && s.texture.seed == standard.seed &&
        s.texture.mapping == standard.mapping) {
      s.texture = TextureSpec{};
      s.texture.kind = TextureKind::image;
      s.texture.path = o.overrides.texture;
      s.texture.mapping = standard.mapping;
      s.texture.scale_m = standard.scale_m;
    }
  return d;
}

// A scene file's non-planarity: the depth range the desired camera sees,
// over its distance.
double depthRange(const RaycastScene& scene, const DepthStudyOptions& o, const Scenario& base) {
  Vector6d d;
  d << 0, 0, o.distance_m, 0, 0, 0;
  RaycastOptions ro;
  ro.threads = 1;
  RaycastRendering r;
  renderRaycast(scene, poseFromVector(d), base.scene.camera, base.scene.width, base.scene.height, ro, r);
  double lo = std::numeric_limits<double>::infinity(), hi = 0;
  for (int v = 0; v < r.depth.rows; ++v)
    for (int u = 0; u < r.depth.cols; ++u)
      if (const float z = r.depth.at<float>(v, u); z > 0) {
        lo = std::min(lo, static_cast<double>(z));
        hi = std::max(hi, static_cast<double>(z));
      }
  if (!(hi > 0)) detail::fail("The desired camera, ", o.distance_m, " m before scene '", o.overrides.scene, "', sees no surface of it.");
  return (hi - lo) / o.distance_m;
}

// paper-nonplanar with the study's camera and image size.
Scenario baseScenario(const DepthStudyOptions& o) {
  Scenario s = scenario("paper-nonplanar");
  if (o.overrides.camera) s.scene.camera = *o.overrides.camera;
  if (o.overrides.width > 0) {
    s.scene.width = o.overrides.width;
    s.scene.height = o.overrides.height;
  }
  return s;
}

std::vector<Backdrop> backdropsOf(const DepthStudyOptions& o) {
  std::vector<Backdrop> out;
  if (!o.overrides.scene.empty()) return out;
  for (const std::string& f : o.families)
    if (f != "relief" && f != "box") out.push_back(parseBackdrop(f));
  return out;
}

// The family: reliefs of amplitude ratio * Z about the mean plane z = 0,
// then a 0.2 x 0.2 m box of height ratio * Z standing on the paper-6dof
// plane, off the optical axis so that its sides show as the camera moves.
std::vector<SceneCase> scenes(const DepthStudyOptions& o) {
  std::vector<SceneCase> out;
  if (!o.overrides.scene.empty()) {
    auto scene = std::make_shared<const RaycastScene>(loadSceneFile(o.overrides.scene), 1);
    const double range = depthRange(*scene, o, baseScenario(o));
    out.push_back({std::filesystem::path(o.overrides.scene).stem().string(), "file", range, scene, o.distance_m});
    return out;
  }
  for (double r : has(o, "relief") ? o.relief_ratios : std::vector<double>{})
    out.push_back({"relief-" + csvNumber(r), "relief", r,
                   std::make_shared<const RaycastScene>(
                       retextured(relief(r * o.distance_m, o.relief_frequency_per_m), o), 1),
                   o.distance_m});
  for (double r : has(o, "box") ? o.object_ratios : std::vector<double>{}) {
    PlaneWithObjectOptions p;
    p.object_size_m = 0.2;
    p.object_position_m = {0.05, -0.03};
    SceneDescription d = planeWithObject(p);
    Surface& box = d.surfaces.at(1);
    box.depth_m = r * o.distance_m;
    box.world_from_surface.translation().z() = -0.5 * box.depth_m;
    out.push_back(
        {"box-" + csvNumber(r), "object", r, std::make_shared<const RaycastScene>(retextured(d, o), 1), o.distance_m});
  }
  // Non-planarity of the occlusion scenes: the wall's depth ratio (+inf
  // before nothing); scene_kind: the backdrop and the objects' texture.
  for (const OcclusionSceneSpec& spec : occlusionFamilies(backdropsOf(o), o.wall_ratios))
    out.push_back({spec.name(), std::string(toString(spec.backdrop)) + (spec.textured_objects ? "-textured" : "-flat"),
                   spec.backdrop == Backdrop::nothing ? std::numeric_limits<double>::infinity() : spec.depth_ratio,
                   std::make_shared<const RaycastScene>(retextured(occlusionScene(spec, o.occlusion_distance_m), o), 1),
                   o.occlusion_distance_m});
  return out;
}

const char* methodOf(const std::string& feature) {
  return feature == "histogram" ? "kernel-photometric" : "photometric";
}

}  // namespace

void DepthStudyOptions::validate() const {
  auto ratios = [](const char* option, const std::vector<double>& v, double max) {
    for (double r : v)
      if (!(std::isfinite(r) && r >= 0 && r <= max))
        detail::fail(option, " values must be in [0, ", max, "], got ", r, ".");
  };
  ratios("--relief-ratios", relief_ratios, 0.9);
  ratios("--object-ratios", object_ratios, 0.9);
  listedOnce("--relief-ratios", spelled(relief_ratios));
  listedOnce("--object-ratios", spelled(object_ratios));
  listedOnce("--wall-ratios", spelled(wall_ratios));
  listedOnce("--families", families);
  listedOnce("--features", features);
  std::vector<std::string> mode_names;
  for (DepthMode m : modes) mode_names.push_back(toString(m));
  listedOnce("--modes", mode_names);
  for (const std::string& f : families)
    if (f != "relief" && f != "box" && f != "wall" && f != "slanted" && f != "nothing")
      detail::fail("Unknown scene family '", f, "' for the depth study; expected relief, box, wall, slanted or nothing.");
  for (double r : wall_ratios)
    if (!(std::isfinite(r) && r >= 1.3 && r <= 1000))
      detail::fail("--wall-ratios values must be in [1.3, 1000], got ", r, ".");
  if (!(std::isfinite(occlusion_distance_m) && occlusion_distance_m > 0))
    detail::fail("--occlusion-distance must be finite and positive, got ", occlusion_distance_m, ".");
  if (depth_edge_radius < -1 || depth_edge_radius > 16)
    detail::fail("--depth-edge-radius must be -1 (the defaults) or in 0..16, got ", depth_edge_radius, ".");
  if (!(std::isfinite(distance_m) && distance_m > 0))
    detail::fail("--distance must be finite and positive, got ", distance_m, ".");
  if (!(std::isfinite(relief_frequency_per_m) && relief_frequency_per_m > 0 && relief_frequency_per_m <= 100))
    detail::fail("--relief-frequency must be in (0, 100] cycles per metre, got ", relief_frequency_per_m, ".");
  if (draws < 1 || draws > 1000000) detail::fail("--draws must be in 1..1000000, got ", draws, ".");
  if (!(std::isfinite(max_translation_m) && max_translation_m >= 0))
    detail::fail("--max-translation must be finite and non-negative, got ", max_translation_m, ".");
  if (!(std::isfinite(max_rotation_deg) && max_rotation_deg >= 0 && max_rotation_deg < 90))
    detail::fail("--max-rotation must be in [0, 90) degrees, got ", max_rotation_deg, ".");
  if (modes.empty()) detail::fail("--modes must name at least one depth mode.");
  if (features.empty()) detail::fail("--features must name at least one feature.");
  for (const std::string& f : features)
    if (f != "histogram" && f != "photometric")
      detail::fail("Unknown feature '", f, "' for the depth study; expected histogram or photometric.");
  if (max_iterations < 1) detail::fail("--max-iterations must be at least 1, got ", max_iterations, ".");
  overrides.validate();
  if (overrides.distance_m != 0 || overrides.plane_width_m != 0)
    detail::fail("The depth study sets its own distances (--distance, --occlusion-distance) and planes; a distance "
                 "or plane size override does not apply to it.");
  if (!overrides.scene.empty() && !overrides.texture.empty())
    detail::fail("--texture retextures the depth study's own scenes; a scene file (--scene ", overrides.scene,
                 ") names its own textures.");
  baseScenario(*this).scene.validate();
  if (depthStudyRunCount(*this) == 0)
    detail::fail("The depth study needs at least one scene: give --families and their ratios.");
}

nlohmann::json toJson(const DepthStudyOptions& o) {
  std::vector<std::string> modes;
  for (DepthMode m : o.modes) modes.push_back(toString(m));
  nlohmann::json j{{"study", "depth"},
          {"relief_ratios", o.relief_ratios},
          {"object_ratios", o.object_ratios},
          {"distance_m", o.distance_m},
          {"relief_frequency_per_m", o.relief_frequency_per_m},
          {"draws", o.draws},
          {"seed", o.seed},
          {"max_translation_m", o.max_translation_m},
          {"max_rotation_deg", o.max_rotation_deg},
          {"modes", modes},
          {"features", o.features},
          {"max_iterations", o.max_iterations},
          {"families", o.families},
          {"wall_ratios", o.wall_ratios},
          {"occlusion_distance_m", o.occlusion_distance_m},
          {"depth_edge_radius", o.depth_edge_radius}};
  addTo(j, o.overrides);
  return j;
}

DepthStudyOptions depthStudyOptionsFromJson(const nlohmann::json& j) {
  DepthStudyOptions o;
  try {
    o.relief_ratios = j.at("relief_ratios").get<std::vector<double>>();
    o.object_ratios = j.at("object_ratios").get<std::vector<double>>();
    o.distance_m = j.at("distance_m");
    o.relief_frequency_per_m = j.at("relief_frequency_per_m");
    o.draws = j.at("draws");
    o.seed = j.at("seed");
    o.max_translation_m = j.at("max_translation_m");
    o.max_rotation_deg = j.at("max_rotation_deg");
    o.modes.clear();
    for (const std::string& m : j.at("modes").get<std::vector<std::string>>()) o.modes.push_back(parse<DepthMode>(m));
    o.features = j.at("features").get<std::vector<std::string>>();
    o.max_iterations = j.at("max_iterations");
    // Studies written before the occlusion scenes existed have reliefs and boxes.
    o.families = j.value("families", o.families);
    o.wall_ratios = j.value("wall_ratios", o.wall_ratios);
    o.occlusion_distance_m = j.value("occlusion_distance_m", o.occlusion_distance_m);
    o.depth_edge_radius = j.value("depth_edge_radius", o.depth_edge_radius);
    o.overrides = sceneOverridesFromJson(j);
    o.overrides.distance_m = 0;  // "distance_m" is the study's own, distance_m above
  } catch (const nlohmann::json::exception& e) {
    detail::fail("The depth study's description is incomplete or malformed: ", e.what());
  }
  o.validate();
  return o;
}

std::size_t depthStudyRunCount(const DepthStudyOptions& o) {
  const std::size_t scenes = (o.overrides.scene.empty() ? 0 : 1) + (has(o, "relief") ? o.relief_ratios.size() : 0) +
                             (has(o, "box") ? o.object_ratios.size() : 0) +
                             occlusionFamilies(backdropsOf(o), o.wall_ratios).size();
  return scenes * static_cast<std::size_t>(o.draws) * o.features.size() * o.modes.size();
}

std::vector<StudyJob> depthStudyJobs(const DepthStudyOptions& o) {
  o.validate();
  const Scenario base = baseScenario(o);
  std::vector<StudyJob> jobs;
  int id = 0;
  for (const SceneCase& sc : scenes(o))
    for (int d = 0; d < o.draws; ++d)
      for (const std::string& feature : o.features)
        for (DepthMode mode : o.modes) {
          const std::string method = feature + "/" + toString(mode);
          const auto setUp = [=] {
            Scenario s = base;
            s.method = histvs::method(methodOf(feature));
            setDepthMode(s.method, mode);
            if (o.depth_edge_radius >= 0) setDepthEdgeRadius(s.method, o.depth_edge_radius);
            s.scene.raycast_scene = sc.scene;
            s.scene.scene_name = sc.name;
            s.scene.raycast.threads = 1;  // the study's threads are the runs
            s.scene.distance_m = s.scene.constant_z = sc.distance_m;
            s.init = drawOffset(o.seed, d, o.max_translation_m, o.max_rotation_deg);
            s.stop.max_iterations = o.max_iterations;
            return s;
          };
          const auto withStudyColumns = [=](StudyRow row) {
            row.push_back({"scene", sc.name});
            row.push_back({"scene_kind", sc.kind});
            row.push_back({"nonplanarity", csvNumber(sc.nonplanarity)});
            row.push_back({"feature", feature});
            row.push_back({"depth_mode", toString(mode)});
            return row;
          };
          StudyRow key = servoRunKey(id, d, method);
          key.insert(key.end(), {{"scene", sc.name}, {"feature", feature}, {"depth_mode", toString(mode)}});
          jobs.push_back({id,
                          [=] {
                            const Scenario s = setUp();
                            return withStudyColumns(servoRunRow(id, d, method, s, runScenario(s)));
                          },
                          key, [=] { return withStudyColumns(failedServoRunRow(id, d, method, setUp())); }});
          ++id;
        }
  return jobs;
}

nlohmann::json depthStudySummary(const std::vector<StudyRow>& rows, const DepthStudyOptions& o) {
  nlohmann::json by_scene = nlohmann::json::object();
  std::map<std::string, std::vector<StudyRow>> per_scene;
  for (const StudyRow& r : rows) per_scene[field(r, "scene")].push_back(r);
  for (const auto& [scene, rs] : per_scene) by_scene[scene] = successByGroup(rs, "method");
  nlohmann::json j = toJson(o);
  j["scenario"] = "paper-nonplanar";
  j["success"] = "final error below 1 mm and 0.1 deg";
  j["precise"] = "final error below 0.1 mm and 0.01 deg";
  j["methods"] = successByGroup(rows, "method");
  j["by_scene"] = by_scene;
  return j;
}

}  // namespace histvs::sim
