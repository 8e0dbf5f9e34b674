#pragma once
// A ball the camera centre must stay in, about where the run started
// (docs/derivation.md [workspace-hold]).
#include "histvs/pose.hpp"

namespace histvs {

// The velocity v (camera frame) held so that the displacement D exp(v T)
// keeps its translation within `radius` of the start: the translation's
// outward part, along the direction n of the camera centre from the start,
// is cut to what takes the camera onto the sphere, (R - |t(D)|) / T, and
// the tangential part kept; the rotation is never touched. A camera
// already outside the ball is sent back towards it. v itself when it stays
// inside.
Vector6d holdInBall(const Pose& displacement, const Vector6d& v, double period, double radius);

}  // namespace histvs
