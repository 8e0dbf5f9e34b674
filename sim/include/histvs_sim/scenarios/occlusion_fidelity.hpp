#pragma once
// Fidelity on the scenes with large depth jumps (raycast/occlusion_scenes.hpp):
// the histogram and photometric interaction matrices built with each depth
// (constant Z, the exact map, the desired view's map, each with the edge
// rule of docs/derivation.md [edge-owner-rule] or without) against central
// differences of re-rendered images.
#include <string>
#include <vector>

#include "histvs_sim/raycast/occlusion_scenes.hpp"
#include "histvs_sim/scenarios/fidelity.hpp"

namespace histvs::sim {

// One way of giving the features depth: a mode and the edge radius of the
// map it gives with the current image (-1: DepthEdgeOptions' default for
// the mode; 0: the map as rendered, holes and empty pixels prepared but no
// edge rule).
struct DepthVariant {
  DepthMode mode = DepthMode::constant;
  int edge_radius = -1;
  // "constant", "exact", "exact-raw", "desired", "desired-raw", "exact-r2", ...
  std::string name() const;
};
// The inverse of name(); throws InvalidArgument naming the text.
DepthVariant parseDepthVariant(const std::string& text);

struct OcclusionFidelityCase {
  OcclusionSceneSpec scene;
  double distance_m = 0.5;  // camera to the objects' front plane; the constant Z
  bool off_goal = false;     // at (4, -3, 5 mm, 0.3, -0.2, 0.4 deg) from the goal
  DepthVariant depth;
};

struct OcclusionFidelityResult {
  FidelityReport histogram;        // the histvs default grid: 5 x 5 cos^2 windows, kernel form, 16 bins
  PhotometricFidelity photometric;  // 1-pixel steps: L_I is a first-order model of single pixels
};

OcclusionFidelityResult measureOcclusionFidelity(const OcclusionFidelityCase& c);

// The case's FidelityCase (camera 320 x 240, 386 px focal length: the depth
// study's), for callers that measure something else on the same scene.
FidelityCase fidelityCaseFor(const OcclusionFidelityCase& c);

}  // namespace histvs::sim
