#pragma once
// The images every benchmark reads: the paper-6dof view of the Klimt
// photograph (procedural texture when it is not installed), rendered at the
// desired pose and at a pose a little away, at the requested size with the
// paper's 45 deg field of view.
#include <opencv2/core/mat.hpp>

#include "histvs/camera.hpp"
#include "histvs_sim/render/planar_scene.hpp"

namespace histvs::bench {

struct BenchImages {
  cv::Mat desired, current;
  cv::Mat depth;  // exact depth of `current`
  CameraParameters camera;
  sim::PlanarScene scene;
};

// Cached per size.
const BenchImages& benchImages(int width, int height);

}  // namespace histvs::bench
