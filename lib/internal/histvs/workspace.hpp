#pragma once
// A ball the camera centre must stay in, about where the run started
// (docs/derivation.md [workspace-hold]).
#include "histvs/pose.hpp"

namespace histvs {

// The velocity v (camera frame) held so that the displacement D exp(v T)
// keeps its translation within `radius` of the start: v itself when the
// step stays inside; otherwise the centre's motion along the direction of
// the centre from the start is clamped so that the step ends on the
// sphere (the far side for a step across the ball), the motion across it
// kept (shortened only when it alone would leave), the rotation never
// touched. A camera already outside the ball is sent back onto it.
Vector6d holdInBall(const Pose& displacement, const Vector6d& v, double period, double radius);

}  // namespace histvs
