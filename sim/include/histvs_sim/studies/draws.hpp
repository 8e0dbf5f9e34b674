#pragma once
// The random initial cameras of the studies: an offset in a ball about the
// desired camera (translation uniform in a ball, rotation uniform in angle
// about a uniformly random axis), or a look-at draw (docs/basin.md): the
// camera anywhere in a box about the desired one, looking at a point of the
// scene near its centre, then rolled about its optical axis. Each draw has
// its own generator, seeded from the study's seed and the draw's index, so a
// draw is the same whichever others run, on every platform.
#include <Eigen/Core>

#include "histvs/pose.hpp"

namespace histvs::sim {

// The initial offset of draw `index` (c*Mc: metres, theta-u radians).
Vector6d drawOffset(unsigned long long seed, int index, double max_translation_m, double max_rotation_deg);

// A look-at draw for a desired camera at distance d in front of the scene
// (its centre, the world origin, on the desired optical axis): the camera
// centre uniform within +-s d in x and y and +-s d / 4 in z of the desired
// one (s the scale), looking at the point of the plane z = 0 at a radius
// uniform in [0.13 s d, 0.53 s d] from the centre in a uniform direction,
// then rolled about its optical axis by an angle uniform in [-R, R].
struct LookAtDraw {
  Eigen::Vector3d position_m;  // the camera centre in the scene frame
  Eigen::Vector2d look_at_m;   // the point of the plane it looks at
  double roll_deg = 0;
};

LookAtDraw drawLookAt(unsigned long long seed, int index, double distance_m, double scale, double max_roll_deg);

// The draw's initial camera in the desired camera frame, c*Mc. Without roll
// the camera is the desired one turned by the shortest rotation that takes
// its optical axis onto the look-at direction, so a zero roll keeps the
// image's "up" as close to the desired one's as the direction allows.
Vector6d lookAtOffset(const LookAtDraw& draw, double distance_m);

}  // namespace histvs::sim
