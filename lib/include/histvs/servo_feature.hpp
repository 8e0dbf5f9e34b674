#pragma once
// What the servo needs of a feature (one stage of a method): set the goal
// from the desired frame, then turn each current frame into normal
// equations. Implement it to give the servo a feature of your own.
#include <array>
#include <string>

#include "histvs/image_view.hpp"
#include "histvs/normal_equations.hpp"

namespace histvs {

// One camera frame: the image and what is known of its depth. depth_map may
// be empty; constant_z is the depth the paper assumes. A colour camera also
// gives its R, G and B planes (same size as `image`, which is then their
// luma); a grey camera leaves them empty, and only the colour features
// (colour_servo_feature.hpp) read them.
struct Frame {
  GreyView image;
  DepthView depth_map;
  double constant_z = 1.0;
  std::array<GreyView, 3> colour = {};

  bool hasColour() const { return !colour[0].empty() && !colour[1].empty() && !colour[2].empty(); }
};

class ServoFeature {
 public:
  virtual ~ServoFeature() = default;
  // Keeps what it needs of the desired frame; the caller's buffers may change afterwards.
  virtual void setDesired(const Frame& desired) = 0;
  // Normal equations at the current frame, with the feature error.
  virtual NormalEquations evaluate(const Frame& current) = 0;
  // A short name for reports ("histogram", "photometric", ...).
  virtual std::string name() const = 0;
};

}  // namespace histvs
