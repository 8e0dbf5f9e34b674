#pragma once
// The planar renderer's shading of its samples under a point light
// (docs/lighting.md [planar-shading]): each sample's point on the plane is
// Z d, with d its ray and Z = N.o / N.d, all in the camera frame.
#include <Eigen/Core>

#include "histvs/camera.hpp"
#include "histvs_sim/render/shading.hpp"

namespace histvs::sim {

// The light of one frame in the camera frame, where the samples' points are
// Z d ([planar-shading]).
struct Lit {
  LightAt light{};
  Material material;
  Eigen::Vector3d normal{0, 0, 1};  // the plane's, on the camera's side
  bool disc = false;
  Eigen::Vector3d disc_centre{0, 0, 0}, disc_normal{0, 0, 1};
  double disc_radius = 0;
};

// Shades samples [first, last) of a line at image points (u_first + m du,
// v) in place: their albedo in `grey` becomes the lit grey level. `n` and
// `no` are the plane's normal and N.o in the camera frame (either side).
void shadeRun(const Lit& l, const Eigen::Vector3d& n, double no, const CameraParameters& cam, double v, double u_first,
              double du, int first, int last, double* grey);

}  // namespace histvs::sim
