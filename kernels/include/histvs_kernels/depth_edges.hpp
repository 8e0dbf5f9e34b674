#pragma once
// The depth map the interaction matrices are built with, prepared from a
// measured or rendered one (docs/derivation.md section 12):
//
// 1. A hole (depth 0: a sensor measured nothing there) takes the largest
//    finite depth measured within `hole_radius` pixels (square
//    neighbourhood), or else counts as empty [depth-holes].
// 2. An empty pixel (+inf: nothing there, the ray caster's miss) stands at
//    `far_depth`, finite so that 1/Z and its differences stay finite; it moves
//    with the rotation only [no-surface-depth].
// 3. A pixel within `edge_radius` pixels (square neighbourhood) of an
//    occlusion edge, where two depths of the neighbourhood differ by more
//    than the factor `edge_ratio`, takes the nearest depth of the
//    neighbourhood: the depth jump moves onto far-surface pixels, so that the
//    central differences of 1/Z weight the edge's line term by the far
//    surface's spline value, and the pixels whose intensity gradient spans
//    the edge move with the occluder that owns it [edge-owner-rule].
//
// No allocation: the caller passes depthEdgesScratchFloats(...) floats.
#include <cstddef>

namespace histvs::kernels {

struct DepthEdgeParameters {
  int edge_radius = 1;      // 0: no edge rule
  double edge_ratio = 1.05;  // > 1
  int hole_radius = 8;      // 0: every hole counts as empty
  float far_depth = 1e6f;   // metres; stands for +inf
};

std::size_t depthEdgesScratchFloats(int width, int height);

// `in`: width x height depths in metres, row r at in + r * stride, each
// positive, 0 or +inf (the caller refuses NaN and negative values). `out`:
// width * height floats, dense rows; every value is finite and positive.
void prepareDepthScalar(const float* in, std::ptrdiff_t stride, int width, int height,
                        const DepthEdgeParameters& params, float* out, float* scratch);

}  // namespace histvs::kernels
