#pragma once
// The albedo (grey level 0..255) of a surface point: its texture looked up
// through the surface's mapping (TextureMapping in scene_description.hpp).
#include "exact_hit.hpp"

namespace histvs::sim {

double albedo(const SurfaceData& s, const ExactHit& hit);
// The same looked up in `texture` (one of the surface's colour planes), of
// the surface texture's size.
double albedo(const SurfaceData& s, const cv::Mat& texture, const ExactHit& hit);

}  // namespace histvs::sim
