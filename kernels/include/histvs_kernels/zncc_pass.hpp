#pragma once
// The zero-mean normalised photometric pass (docs/derivation.md
// [zncc-error], [zncc-normal-equations]): per tile t of the image, the sums
// from which the library rebuilds each tile's zero-mean normalised
// residuals n - n* and their normal equations, in one walk over the pixels:
//
//   N, sum I, sum I^2, sum D, sum D^2, sum I D, sum L, sum I L, sum D L, sum L L^T
//
// and, to remove a plane a + b u' + c v' rather than a mean, the same sums
// weighted by the tile-centred coordinates u', v' (docs/derivation.md
// [zncc-plane]):
//
//   sum u', sum v', sum u'^2, sum u'v', sum v'^2, sum u'I, sum v'I, sum u'D, sum v'D, sum u'L, sum v'L
//
// with I the current intensity, D the desired one, and L the luminance
// interaction row L_I of the gradient image (the current image or the
// desired one), docs/derivation.md [luminance-interaction]. A pixel whose
// grey level, in either image, lies outside [valid_low, valid_high] is left
// out: a saturated pixel does not follow a change of gain and offset.
#include <cstddef>

#include "histvs_kernels/types.hpp"

namespace histvs::kernels {

// A pixel rectangle [u_begin, u_end) x [v_begin, v_end).
struct Tile {
  int u_begin = 0, u_end = 0, v_begin = 0, v_end = 0;
};

// The layout of one tile's sums.
enum ZnccSum : int {
  kZnccCount = 0,
  kZnccSumI = 1,
  kZnccSumII = 2,
  kZnccSumD = 3,
  kZnccSumDD = 4,
  kZnccSumID = 5,
  kZnccSumL = 6,    // 6 entries
  kZnccSumIL = 12,  // 6
  kZnccSumDL = 18,  // 6
  kZnccSumLL = 24,  // 21: the upper triangle of sum L L^T, row by row
  // With a plane (ZnccPassInput::plane); u' = (u - centre) / tile width,
  // v' = (v - centre) / tile height, so both lie in [-1/2, 1/2].
  kZnccSumU = 45,
  kZnccSumV = 46,
  kZnccSumUU = 47,
  kZnccSumUV = 48,
  kZnccSumVV = 49,
  kZnccSumUI = 50,
  kZnccSumVI = 51,
  kZnccSumUD = 52,
  kZnccSumVD = 53,
  kZnccSumUL = 54,  // 6
  kZnccSumVL = 60,  // 6
  kZnccSums = 66,
};

// u' and v' of a pixel in its tile.
inline double tileU(const Tile& t, int u) { return (u - 0.5 * (t.u_begin + t.u_end - 1)) / (t.u_end - t.u_begin); }
inline double tileV(const Tile& t, int v) { return (v - 0.5 * (t.v_begin + t.v_end - 1)) / (t.v_end - t.v_begin); }

struct ZnccPassInput {
  GreyImage current;
  GreyImage desired;         // same size as current
  GreyImage gradient_image;  // the image L_I is taken from
  int valid_low = 1, valid_high = 254;
  bool plane = false;  // also the u', v' sums
  Depth depth;
  Intrinsics camera;
  GradientFilter gradient = GradientFilter::visp7;
  const Tile* tiles = nullptr;  // inside the filter's reach of the border
  int tile_count = 0;
};

// Scalar double reference: tile_count * kZnccSums doubles, overwritten (the
// u', v' sums are zero unless in.plane).
void znccPassScalar(const ZnccPassInput& in, double* sums);
// Vectorised (Highway, run-time dispatch, like the other passes); the same
// sums to float rounding. Never allocates.
void znccPass(const ZnccPassInput& in, double* sums);

}  // namespace histvs::kernels
