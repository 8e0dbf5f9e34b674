#pragma once
// Double-precision intersection of a ray with the primitive Embree reported.
// Embree finds which primitive a ray meets in single precision; the depth,
// texture coordinates and normal are then recomputed here in double, so that
// a plane renders as the planar renderer's exact ray-plane intersection and
// the depth handed to the depth-approximation studies carries no float error.
#include <Eigen/Core>

#include "raycast_scene_impl.hpp"

namespace histvs::sim {

struct ExactHit {
  double t = 0;        // ray parameter; the camera-frame depth when the direction has z = 1 in the camera frame
  Eigen::Vector3d p;   // hit point, surface frame
  Eigen::Vector3d n;   // unit normal, surface frame (orientation arbitrary)
  unsigned prim = 0;   // Embree primitive id
  double b1 = 0, b2 = 0;  // triangle barycentrics (heightfield, mesh)
};

// Planes and box faces: the intersection with face `prim / 2` (a plane is one
// face), true when it lies inside the face's rectangle, edges included, as in
// the planar renderer. The ray is in the surface frame.
bool rectangleHit(const SurfaceData& s, unsigned prim, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
                  ExactHit& hit);

// Any surface kind; the ray is in the world frame. `t_embree` chooses the
// sphere's root and stands in where the double computation degenerates
// (a ray grazing the primitive).
void exactHit(const SurfaceData& s, unsigned prim, const Eigen::Vector3d& origin_world,
              const Eigen::Vector3d& dir_world, float t_embree, ExactHit& hit);

}  // namespace histvs::sim
