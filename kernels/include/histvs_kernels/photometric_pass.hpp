#pragma once
// The photometric pass (Collewet & Marchand; MATH.md s.5): over the pixels
// inside the border, the error e = I - I*, the luminance interaction L_I
// (MATH.md s.2) taken from the gradient of the current or of the desired
// image, and the normal equations H = sum L_I^T L_I, g = sum L_I^T e,
// accumulated without materialising the N x 6 matrix.
#include <cstddef>

#include "histvs_kernels/types.hpp"

namespace histvs::kernels {

struct PhotometricPassInput {
  GreyImage current;
  GreyImage desired;  // same size as current
  Depth depth;        // depth used in L_I
  Intrinsics camera;
  GradientFilter gradient = GradientFilter::central;
  bool gradient_from_desired = true;  // ViSP's default: L at the desired image
  int border = 1;                     // at least gradientRadius(gradient)
};

struct PhotometricNormalEquations {
  double H[36] = {};  // row-major 6 x 6
  double g[6] = {};
  double sum_squared_error = 0;
  long pixel_count = 0;
};

void photometricPassScalar(const PhotometricPassInput& in, PhotometricNormalEquations* out);

// The same quantities materialised, for tests: L is pixel_count x 6
// row-major, e has pixel_count entries, in raster order over the pixels
// inside the border. Sizes: photometricPixelCount(in).
std::size_t photometricPixelCount(const PhotometricPassInput& in);
void photometricInteractionScalar(const PhotometricPassInput& in, double* L, double* e);

}  // namespace histvs::kernels
