#pragma once
// Scenes with large depth jumps (issue 14): a box and a sphere floating
// before a textured wall at a given depth ratio, before a wall at an angle,
// or before nothing (the renderer's uniform background). The objects are
// textured, or flat-shaded (uniform albedo under a directional light, so
// that only their faces' shading and their silhouettes show).
//
// The world origin is on the objects' front plane, so a camera at
// cMo = (0, 0, Z) looks at the objects from distance Z, and the wall stands
// at world z = (ratio - 1) Z, behind them.
#include <memory>
#include <string>
#include <vector>

#include "histvs_sim/raycast/raycast_scene.hpp"
#include "histvs_sim/raycast/scene_description.hpp"

namespace histvs::sim {

enum class Backdrop {
  wall,     // a fronto-parallel textured wall at ratio * Z
  slanted,  // the same wall turned 40 deg about the vertical
  nothing,  // no wall: the background grey where nothing is hit
};

const char* toString(Backdrop b);
// "wall", "slanted" or "nothing"; throws InvalidArgument naming the text.
Backdrop parseBackdrop(const std::string& text);

struct OcclusionSceneSpec {
  Backdrop backdrop = Backdrop::wall;
  double depth_ratio = 3;     // wall depth over object depth; unused before nothing
  bool textured_objects = true;
  // "wall-3-textured", "slanted-3-flat", "nothing-textured", ...
  std::string name() const;
};

// distance_m: the camera's distance to the objects' front plane.
SceneDescription occlusionScene(const OcclusionSceneSpec& spec, double distance_m);

// The families the fidelity tests and the depth study run: for each backdrop
// asked for, textured and flat objects, at every ratio for the walls.
std::vector<OcclusionSceneSpec> occlusionFamilies(const std::vector<Backdrop>& backdrops,
                                                  const std::vector<double>& ratios);

}  // namespace histvs::sim
