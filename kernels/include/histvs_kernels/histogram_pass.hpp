#pragma once
// The per-window histogram pass (docs/derivation.md [one-pass-moments],
// [spline-form], [kernel-moments]): one walk over the pixels of each window
// accumulating, per base bin i0 = floor(Ibar) (clamped to bins - 2) and
// fraction f = Ibar - i0, the moments from which the library rebuilds the
// histogram and its Jacobian:
//
//   column 0        A[i0] += w
//   column 1        B[i0] += w f
//   spline form     G[i0] += w L_I                 columns 2..7
//   kernel form     D[i0] += c(x), E[i0] += f c(x) columns 2..7, 8..13
//
// so that p(i) = (A[i] - B[i] + B[i-1]) / W with W = sum_i A[i], and
//   spline:  dp(i)/dr = s (G[i-1] - G[i]) / W,   s = (bins - 1) / 255
//   kernel:  dp(i)/dr = (D[i] - E[i] + E[i-1]) / W
// where c(x) = dw/dx Lx + dw/dy Ly + w (dLx/dx + dLy/dy) (docs/derivation.md
// [kernel-weight]).
//
// Every implementation (the scalar reference here, the vectorised ones) fills
// the same table; the tests hold them to each other.
#include <cstddef>

#include "histvs_kernels/types.hpp"

namespace histvs::kernels {

constexpr int tableColumns(JacobianForm form) { return form == JacobianForm::spline ? 8 : 14; }

// A separable weighting window w(u, v) = wu[u - u_begin] * wv[v - v_begin] on
// the pixel rectangle [u_begin, u_end) x [v_begin, v_end). dwu and dwv hold
// the derivatives of wu and wv with respect to the pixel coordinate.
struct Window {
  int u_begin = 0, u_end = 0, v_begin = 0, v_end = 0;
  const double* wu = nullptr;
  const double* wv = nullptr;
  const double* dwu = nullptr;
  const double* dwv = nullptr;
  // A row with v_begin < v_split < v_end, or 0 for none. The vectorised
  // kernel-form pass sums the window's rows above it and below it
  // separately and adds the two, so that two threads may each take one half
  // (histogramPass, docs/derivation.md [kernel-moments], "Threads"). A cos2
  // grid puts it where the next window of the column starts.
  int v_split = 0;
};

// Windows with the same columns and u factors: the passes walk them together.
inline bool sameColumns(const Window& a, const Window& b) {
  return a.u_begin == b.u_begin && a.u_end == b.u_end && a.wu == b.wu && a.dwu == b.dwu;
}

struct HistogramPassInput {
  GreyImage image;
  // When set, intensities are read from here instead of image.data (same
  // size and stride in elements). Used to evaluate histograms of perturbed,
  // non-integer images; the 8-bit path is the one that matters for speed.
  const double* float_image = nullptr;
  Depth depth;
  Intrinsics camera;
  GradientFilter gradient = GradientFilter::central;
  JacobianForm form = JacobianForm::spline;
  int bins = 16;
  const Window* windows = nullptr;
  int window_count = 0;
};

constexpr std::size_t tableSize(const HistogramPassInput& in) {
  return static_cast<std::size_t>(in.window_count) * static_cast<std::size_t>(in.bins) *
         static_cast<std::size_t>(tableColumns(in.form));
}

// Scalar double-precision reference. `table` holds tableSize(in) doubles,
// laid out window-major, then bin, then column; it is overwritten.
void histogramPassScalar(const HistogramPassInput& in, double* table);

}  // namespace histvs::kernels
