#pragma once
// histvs study depth: how far the paper's constant-depth assumption holds.
// Closed-loop runs on ray-cast scenes of growing non-planarity (a sinusoidal
// relief, a box standing on the plane, objects floating before a far wall
// or before nothing), from the same random initial
// offsets, with the interaction matrices built from each depth mode
// (constant Z, the exact depth of the current view, the desired view's
// depth map), for the histogram feature and for photometric servoing.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "histvs/depth_mode.hpp"
#include "histvs_sim/scenarios/scene_overrides.hpp"
#include "histvs_sim/studies/study_runner.hpp"

namespace histvs::sim {

struct DepthStudyOptions {
  // Relief amplitude over the mean depth, and box height over the mean
  // depth: the non-planarity of each scene of the family.
  std::vector<double> relief_ratios{0.0, 0.1, 0.2, 0.3, 0.5};
  std::vector<double> object_ratios{0.1, 0.2, 0.3, 0.5};
  // The scene families: "relief" (at relief_ratios), "box" (at
  // object_ratios), and the scenes with large depth jumps
  // (raycast/occlusion_scenes.hpp): objects before a "wall" (at each of
  // wall_ratios), a "slanted" wall or "nothing", textured and flat, seen
  // from occlusion_distance_m.
  std::vector<std::string> families{"relief", "box"};
  std::vector<double> wall_ratios{1.5, 3, 10, 30};
  double occlusion_distance_m = 0.5;
  // The map modes' occlusion-edge radii (DepthEdgeOptions) set to this when
  // it is not -1 (their defaults); 0 gives the maps as rendered, to compare
  // the edge rule with its absence in closed loop.
  int depth_edge_radius = -1;
  double distance_m = 0.8;            // desired camera to the mean plane
  double relief_frequency_per_m = 1.25;  // one relief period spans most of the view
  int draws = 10;
  unsigned long long seed = 1;
  double max_translation_m = 0.05;
  double max_rotation_deg = 10.0;
  std::vector<DepthMode> modes{DepthMode::constant, DepthMode::exact, DepthMode::desired};
  // "histogram" (the histvs method: kernel-gradient bins, photometric
  // finish) and "photometric" (ViSP's law), as in study compare.
  std::vector<std::string> features{"histogram", "photometric"};
  int max_iterations = 800;
  // The user's scene or texture (scene_overrides.hpp): a scene file is the
  // study's one scene in place of the families, seen from distance_m (its
  // non-planarity the desired view's depth range over distance_m); a
  // texture replaces the default one on the families' planes and walls; the
  // camera and the image size replace paper-nonplanar's. The distance and
  // plane size are the study's own (distance_m, occlusion_distance_m).
  SceneOverrides overrides;
  void validate() const;
};

nlohmann::json toJson(const DepthStudyOptions& o);
// Throws InvalidArgument when a key is missing or has the wrong type.
DepthStudyOptions depthStudyOptionsFromJson(const nlohmann::json& j);

// Every run of the study, in a fixed order: scene, draw, feature, mode.
std::vector<StudyJob> depthStudyJobs(const DepthStudyOptions& o);
std::size_t depthStudyRunCount(const DepthStudyOptions& o);
// Per method (feature/mode) and per scene: runs, successes (below 1 mm and
// 0.1 deg), their rate and the median iterations of the successes.
nlohmann::json depthStudySummary(const std::vector<StudyRow>& rows, const DepthStudyOptions& o);

}  // namespace histvs::sim
