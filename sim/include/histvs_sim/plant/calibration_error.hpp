#pragma once
// A servo that does not know the truth: the camera parameters and the
// constant depth it is given are off from those the renderer uses, as a
// real camera's calibration and a guessed depth are (docs/real-robot.md).
#include "histvs/camera.hpp"

namespace histvs::sim {

struct CalibrationError {
  // The servo's focal lengths are px (1 + focal) and py (1 + focal).
  double focal = 0;
  // Its principal point is (u0 + u0_px, v0 + v0_px).
  double u0_px = 0, v0_px = 0;
  // Its constant depth is Z (1 + depth).
  double depth = 0;

  bool any() const { return focal != 0 || u0_px != 0 || v0_px != 0 || depth != 0; }
  // Throws InvalidArgument naming the first bad field.
  void validate() const;
  // The camera and the depth the servo is given for the true ones.
  CameraParameters believedCamera(const CameraParameters& truth) const;
  double believedDepth(double z) const { return z * (1 + depth); }
};

}  // namespace histvs::sim
