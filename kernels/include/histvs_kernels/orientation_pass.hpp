#pragma once
// The per-window gradient-orientation histogram pass (docs/derivation.md
// [orientation-histogram], [orientation-levels], [orientation-kernel-form],
// [orientation-spline-form]): per pixel, the gradient G in normalised
// units, its magnitude m and its angle's level (one of kOrientationLevels
// around the circle), binned at the level's angle with the hat spline (bins
// centred at 2 pi j / bins, the last bin's upper neighbour is bin 0),
// weighted by the window and by m; the level's direction e stands for the
// gradient's in the Jacobian. The moments are, per base bin i0 and
// fraction f,
//
//   column 0         A[i0] += w m
//   column 1         B[i0] += w m f
//   columns 2..7     X[i0] += x            (the terms carried by the spline value)
//   columns 8..13    Y[i0] += f x
//   columns 14..19   R[i0] += r            (the terms carried by its derivative)
//
// from which the library rebuilds, with a = bins / (2 pi) and circular bin
// indices, F(j) = A[j] - B[j] + B[j-1] and
// dF(j)/dv = X[j] - Y[j] + Y[j-1] + a (R[j] - R[j-1]). x and r are, per form:
//   kernel:  x = m c_k - w m alpha,                r = w m beta
//   spline:  x = -w ((H g).[Lx; Ly] + m alpha),    r = w ((H g_perp).[Lx; Ly] + m beta)
// with alpha, beta the flow-Jacobian terms and H the image Hessian.
#include <cstddef>

#include "histvs_kernels/histogram_pass.hpp"
#include "histvs_kernels/types.hpp"

namespace histvs::kernels {

constexpr int kOrientationColumns = 20;
// Levels of the gradient's angle, 1.4 degrees apart (docs/derivation.md
// [orientation-levels]); level l is centred at 2 pi l / kOrientationLevels.
constexpr int kOrientationLevels = 256;

// The level of the angle of (gx, gy), not both zero: the nearest centre,
// in double (the reference's and the tests' rounding).
int orientationLevel(double gx, double gy);
// The direction (cos, sin) of every level's centre, in pairs: ex of level l
// at [2 l], ey at [2 l + 1]. One table for the reference and the vectorised
// pass, so that both take the same doubles.
const double* orientationLevelDirections();

struct OrientationPassInput {
  GreyImage image;
  // When set, intensities are read from here instead (same size and
  // stride): for derivative checks on perturbed images.
  const double* float_image = nullptr;
  Depth depth;
  Intrinsics camera;
  GradientFilter gradient = GradientFilter::central;
  // spline: through the image's second derivatives; kernel: the derivative
  // moved onto the window weights (needs cos^2-like windows).
  JacobianForm form = JacobianForm::kernel;
  int bins = 12;
  const Window* windows = nullptr;  // at least gradientRadius + 1 pixels inside the image
  int window_count = 0;
};

constexpr std::size_t orientationTableSize(const OrientationPassInput& in) {
  return static_cast<std::size_t>(in.window_count) * static_cast<std::size_t>(in.bins) * kOrientationColumns;
}

// Scalar double reference; the table (window-major, then bin, then column)
// is overwritten.
void orientationPassScalar(const OrientationPassInput& in, double* table);
// Floats of scratch orientationPass needs; depends on the image width, the
// windows and the bin count (not on the image, depth or form).
std::size_t orientationScratchFloats(const OrientationPassInput& in);
// Vectorised (Highway, run-time dispatch); the same table to float rounding
// (a pixel whose angle lies within float rounding of the edge between two
// levels may take the other one). With in.float_image set, or more than 64 bins,
// this is the scalar reference. Never allocates: the caller gives
// orientationScratchFloats(in) floats of scratch.
void orientationPass(const OrientationPassInput& in, double* table, float* scratch);

}  // namespace histvs::kernels
