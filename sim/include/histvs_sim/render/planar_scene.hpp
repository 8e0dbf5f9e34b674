#pragma once
// A textured rectangle: the plane z = 0 of the object frame, centred on its
// origin, x to the right and y down along the texture's rows, so that a
// camera at cMo = (0, 0, Z) with no rotation sees the texture upright.
#include <array>
#include <opencv2/core/mat.hpp>

namespace histvs::sim {

struct PlanarScene {
  cv::Mat texture;        // CV_8UC1, stretched over the whole rectangle
  double width_m = 0.36;  // along the object x axis
  double height_m = 0.258;
  // R, G and B planes (CV_8UC1, the size of `texture`) of a colour scene,
  // which then renders colour and, as its grey image, their luma; empty: grey.
  std::array<cv::Mat, 3> colour = {};

  bool isColour() const { return !colour[0].empty(); }
  // Throws InvalidArgument on an empty texture, colour planes that are not
  // three 8-bit planes of the texture's size, or a non-positive size.
  void validate() const;
};

}  // namespace histvs::sim
