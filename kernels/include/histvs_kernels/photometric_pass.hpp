#pragma once
// The photometric pass (Collewet & Marchand; docs/derivation.md
// [photometric-error], [normal-equations]): over the pixels inside the
// border, the error e = I - I*, the luminance interaction L_I
// (docs/derivation.md [luminance-interaction]) taken from the gradient of the current or of the desired
// image, and the normal equations H = sum L_I^T L_I, g = sum L_I^T e,
// accumulated without materialising the N x 6 matrix.
#include <cstddef>
#include <cstdint>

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

// Robust (Tukey-weighted) photometric normal equations, in two passes that
// never materialise L. The errors e = I - I* are integers in [-255, 255], so
// their median and MAD come from a 511-bin histogram in O(N):
//
//   1. photometricErrorHistogram[Scalar]: count[e + 255] over the pixels
//      inside the border. Counts add: the histogram of several strips of
//      one image is the sum of the strips' histograms (addErrorHistogram).
//   2. tukeyScale(histogram): median and MAD exactly as
//      std::nth_element's element n / 2 of the errors, then of |e - median|
//      (n the pixel count), and cut = 4.685 max(1.4826 MAD, 1).
//   3. robustPhotometricPass[Scalar]: with r = (e - median) / cut and
//      Tukey's biweight w = (1 - r^2)^2 for |r| < 1, else 0,
//        H = sum w L_I^T L_I,  g = sum w e L_I^T,
//      sum_squared_error = sum e^2 (unweighted), pixel_count = n.
constexpr int kErrorLevels = 511;

struct PhotometricErrorHistogram {
  std::uint32_t count[kErrorLevels] = {};  // count[e + 255]
  long pixel_count = 0;
};

void photometricErrorHistogramScalar(const PhotometricPassInput& in, PhotometricErrorHistogram* out);

// Adds `part` into `total`.
void addErrorHistogram(const PhotometricErrorHistogram& part, PhotometricErrorHistogram* total);

struct TukeyScale {
  double median = 0;  // of e
  double mad = 0;     // median of |e - median|
  double cut = 4.685;  // 4.685 max(1.4826 mad, 1): r = (e - median) / cut
};

// From the histogram of all the pixels the weights apply to. An empty
// histogram gives median 0, MAD 0.
TukeyScale tukeyScale(const PhotometricErrorHistogram& histogram);

void robustPhotometricPassScalar(const PhotometricPassInput& in, const TukeyScale& scale,
                                 PhotometricNormalEquations* out);

// The same quantities materialised, for tests: L is pixel_count x 6
// row-major, e has pixel_count entries, in raster order over the pixels
// inside the border. Sizes: photometricPixelCount(in).
std::size_t photometricPixelCount(const PhotometricPassInput& in);
void photometricInteractionScalar(const PhotometricPassInput& in, double* L, double* e);

}  // namespace histvs::kernels
