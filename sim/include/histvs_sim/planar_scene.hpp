#pragma once
// A textured rectangle: the plane z = 0 of the object frame, centred on its
// origin, x to the right and y down along the texture's rows, so that a
// camera at cMo = (0, 0, Z) with no rotation sees the texture upright.
#include <opencv2/core/mat.hpp>

namespace histvs::sim {

struct PlanarScene {
  cv::Mat texture;        // CV_8UC1, stretched over the whole rectangle
  double width_m = 0.36;  // along the object x axis
  double height_m = 0.258;

  // Throws InvalidArgument on an empty texture or a non-positive size.
  void validate() const;
};

}  // namespace histvs::sim
