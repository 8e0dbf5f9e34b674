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
//
// In a servo the median and MAD seldom change from one frame to the next, so
// a caller may check a guess (the previous frame's) in place of steps 1-2
// (docs/derivation.md [robust-scale-check]): photometricScaleCounts[Scalar]
// counts, for integers m and a, the pixels with e < m, e <= m, |e - m| < a
// and |e - m| <= a. Element k = n / 2 of the sorted errors is m exactly when
// #(e < m) <= k < #(e <= m), and element k of the sorted |e - m| is a exactly
// when #(|e - m| < a) <= k < #(|e - m| <= a) (scaleHolds). When both hold,
// tukeyScale(m, a) is the scale step 2 would give, to the bit.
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
// The scale of a median and a MAD: cut = 4.685 max(1.4826 mad, 1).
TukeyScale tukeyScale(int median, int mad);

struct TukeyScaleCounts {
  int median = 0, mad = 0;  // the guess counted against
  long below_median = 0;    // #(e < median)
  long up_to_median = 0;    // #(e <= median)
  long below_mad = 0;       // #(|e - median| < mad)
  long up_to_mad = 0;       // #(|e - median| <= mad)
  long pixel_count = 0;
};

void photometricScaleCountsScalar(const PhotometricPassInput& in, int median, int mad, TukeyScaleCounts* out);
// Whether the counted guess is the median and MAD of the counted pixels. Never
// for no pixels (their scale is tukeyScale's default).
bool scaleHolds(const TukeyScaleCounts& counts);

void robustPhotometricPassScalar(const PhotometricPassInput& in, const TukeyScale& scale,
                                 PhotometricNormalEquations* out);

// The same quantities materialised, for tests: L is pixel_count x 6
// row-major, e has pixel_count entries, in raster order over the pixels
// inside the border. Sizes: photometricPixelCount(in).
std::size_t photometricPixelCount(const PhotometricPassInput& in);
void photometricInteractionScalar(const PhotometricPassInput& in, double* L, double* e);

}  // namespace histvs::kernels
