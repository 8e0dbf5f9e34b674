#pragma once
// The joint-histogram passes of mutual-information servoing (Dame &
// Marchand, T-RO 2011; docs/derivation.md section 13). Intensities are
// scaled to Ibar = I (Nc - 1) / 255 and smoothed by a B-spline phi of order
// 3 (quadratic) or 4 (cubic) in both images; bins run over -1 .. Nc, the
// extra bin at each end catching the spline's tails, so that every pixel
// spreads a weight of exactly one over them ([mi-bins]). With B = Nc + 2
// and b = i + 1 the stored index of bin i, each window k fills
//
//   P[a][b]       += w phi(Ibar - i_a) phi(Ibar* - j_b)                     [mi-joint-histogram]
//   D[a][b][0..5] += w phi'(Ibar - i_a) s L_I phi(Ibar* - j_b)              spline form [mi-spline-form]
//               or  phi(Ibar - i_a) c_b(x)                                  kernel form [mi-kernel-form]
//
// (s = (Nc - 1) / 255, L_I of docs/derivation.md [luminance-interaction]
// from the gradient image, c_b of [mi-kernel-weight] from the window and
// the desired image), and the curvature pass fills, for given per-bin
// weights t[a][b],
//
//   S[0..20]      += w (sum_ab phi''(Ibar - i_a) phi(Ibar* - j_b) t[a][b]) s^2 L_I^T L_I   [mi-curvature]
//
// (upper triangle of the 6 x 6, row by row). Every implementation, the
// scalar double references here and the vectorised passes, fills the same
// tables; the tests hold them to each other.
#include <cstddef>
#include <cstdint>

#include "histvs_kernels/histogram_pass.hpp"
#include "histvs_kernels/types.hpp"

namespace histvs::kernels {

struct JointHistogramInput {
  GreyImage current;  // I
  GreyImage desired;  // I*, same size
  // When set, the current intensities are read from here instead of
  // current.data (same size and stride in elements): for derivative checks
  // on non-integer images. Intensities must stay in [0, 255]: below 0 or
  // above 255 the spline's tail leaves the bins.
  const double* float_current = nullptr;
  // The image whose gradient gives L_I in the spline form and the curvature
  // pass (current.data when null; the desired image for the Hessian at the
  // desired pose; a fixed image in derivative checks).
  const std::uint8_t* gradient_image = nullptr;
  std::ptrdiff_t gradient_stride = 0;
  Depth depth;
  Intrinsics camera;
  GradientFilter gradient = GradientFilter::central;
  JacobianForm form = JacobianForm::spline;
  int bins = 8;    // Nc, 2..64
  int order = 4;   // B-spline order: 3 (quadratic) or 4 (cubic)
  bool derivatives = true;  // fill D (otherwise only P)
  const Window* windows = nullptr;
  int window_count = 0;
};

// B = Nc + 2 bins per image.
constexpr int miBinCount(int bins) { return bins + 2; }
// Doubles per window of the joint-histogram table: P (B^2), then D (B^2 x 6).
constexpr std::size_t jointTableStride(int bins) {
  return static_cast<std::size_t>(miBinCount(bins)) * static_cast<std::size_t>(miBinCount(bins)) * 7;
}
constexpr std::size_t jointTableSize(const JointHistogramInput& in) {
  return jointTableStride(in.bins) * static_cast<std::size_t>(in.window_count);
}
// Doubles per window of the curvature table: the upper triangle of S.
constexpr int kCurvatureColumns = 21;

// The centred B-spline of order 3 or 4 and its first two derivatives at t.
struct SplineValue {
  double phi = 0, d1 = 0, d2 = 0;
};
SplineValue bspline(int order, double t);

// Scalar double references; tables are overwritten.
void jointHistogramPassScalar(const JointHistogramInput& in, double* table);
// weights: B^2 per window, window-major; out: kCurvatureColumns per window.
void jointCurvaturePassScalar(const JointHistogramInput& in, const double* weights, double* out);

// The vectorised passes (Google Highway, dispatched like simd.hpp's passes
// and following its forceTarget): the same tables up to float rounding of
// the per-pixel terms. They never allocate.
void jointHistogramPass(const JointHistogramInput& in, double* table);
void jointCurvaturePass(const JointHistogramInput& in, const double* weights, double* out);

}  // namespace histvs::kernels
