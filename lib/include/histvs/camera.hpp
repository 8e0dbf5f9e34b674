#pragma once
#include "histvs_kernels/types.hpp"

namespace histvs {

// Pinhole intrinsics in pixels: u = u0 + px x, v = v0 + py y (docs/derivation.md [pinhole]).
struct CameraParameters {
  double px = 386.0;
  double py = 386.0;
  double u0 = 160.0;
  double v0 = 120.0;

  // Throws InvalidArgument unless px, py are finite and positive and u0, v0 finite.
  void validate() const;
  kernels::Intrinsics intrinsics() const { return {px, py, u0, v0}; }
};

}  // namespace histvs
