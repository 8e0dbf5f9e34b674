#pragma once
// What the servo loop needs of a feature: set the goal from the desired
// frame, then turn each current frame into normal equations.
#include <string>

#include <nlohmann/json.hpp>

#include "histvs/image_view.hpp"
#include "histvs/photometric.hpp"

namespace histvs {

// One camera frame: the image and what is known of its depth. depth_map may
// be empty; constant_z is the depth the paper assumes.
struct Frame {
  GreyView image;
  DepthView depth_map;
  double constant_z = 1.0;
};

class ServoFeature {
 public:
  virtual ~ServoFeature() = default;
  virtual void setDesired(const Frame& desired) = 0;
  // Normal equations at the current frame, with the feature error that the
  // loop records.
  virtual NormalEquations evaluate(const Frame& current, int iteration) = 0;
  // Human-readable name and every option, for reports.
  virtual std::string name() const = 0;
  virtual nlohmann::json describe() const = 0;
  // Which stage of a multi-stage feature is active (0 for single-stage ones).
  virtual int phase() const { return 0; }
  // Called by the loop after each velocity, with it; a staged feature may
  // use it to decide when to switch.
  virtual void observeVelocity(const Vector6d& /*v*/) {}
  // Called when a stopping rule fires: a staged feature moves to its next
  // stage and returns true (the loop goes on), a single-stage one returns false.
  virtual bool advance() { return false; }
};

}  // namespace histvs
