#pragma once
// Which depth the interaction matrices are built with (docs/derivation.md [point-motion]: every
// row of L_x carries 1/Z). The paper assumes one constant Z; a simulator or
// an RGB-D sensor knows the depth of every pixel at the current pose; the
// depth map seen at the desired pose is what a teach-and-repeat set-up can
// record once.
#include <vector>

#include "histvs/names.hpp"
#include "histvs/servo_feature.hpp"

namespace histvs {

enum class DepthMode : int {
  constant,  // the frame's constant_z everywhere (the paper)
  exact,     // the current frame's depth map
  desired,   // the desired frame's depth map, kept from setDesired
};

// The depth a feature works with, frame after frame, in a given mode.
class DepthSelector {
 public:
  explicit DepthSelector(DepthMode mode = DepthMode::constant) : mode_(mode) {}
  DepthMode mode() const { return mode_; }
  // Keeps a copy of the desired frame's depth map when the mode needs it.
  // Throws InvalidArgument when the mode needs a depth map and the frame has none.
  void setDesired(const Frame& desired);
  // The depth map to use for `current`, or an empty view for constant Z.
  // Throws InvalidArgument when the exact mode meets a frame without a depth map.
  DepthView select(const Frame& current) const;
  // The desired frame's depth map (empty when the mode is constant).
  DepthView desired() const { return desired_view_; }

 private:
  DepthMode mode_;
  std::vector<float> desired_;
  DepthView desired_view_;
};

}  // namespace histvs
