#pragma once
// The world-fixed point light the lighting tests of both renderers put
// their hand-computed pixels under (docs/lighting.md).
#include <Eigen/Core>

#include "histvs_sim/render/shading.hpp"

namespace histvs::test {

// Ambient 0.25, unit intensity at 0.3 m.
inline sim::PointLight worldLight(const Eigen::Vector3d& position) {
  sim::PointLight l;
  l.attached = sim::LightAttachment::world;
  l.position = position;
  l.ambient = 0.25;
  l.intensity = 1;
  l.reference_distance_m = 0.3;
  return l;
}

}  // namespace histvs::test
