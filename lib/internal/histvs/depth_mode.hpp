#pragma once
// Which depth the interaction matrices are built with (docs/derivation.md [point-motion]: every
// row of L_x carries 1/Z). The paper assumes one constant Z; a simulator or
// an RGB-D sensor knows the depth of every pixel at the current pose; the
// depth map seen at the desired pose is what a teach-and-repeat set-up can
// record once. The map modes prepare each map before use: holes filled, the
// empty background put far away, occlusion edges given to the surface that
// owns them (docs/derivation.md section 12; prepared_depth.hpp).
#include <vector>

#include "histvs/names.hpp"
#include "histvs/prepared_depth.hpp"
#include "histvs/servo_feature.hpp"
#include "histvs/stage_options.hpp"

namespace histvs {

// The depth a feature works with, frame after frame, in a given mode.
class DepthSelector {
 public:
  explicit DepthSelector(DepthMode mode = DepthMode::constant, const DepthEdgeOptions& edges = {});
  DepthMode mode() const { return mode_; }
  const DepthEdgeOptions& edges() const { return edges_; }
  // Keeps the desired frame's depth map, prepared, when the mode needs it.
  // Throws InvalidArgument when the mode needs a depth map and the frame has
  // none, or when the map holds a NaN or negative depth.
  void setDesired(const Frame& desired);
  // The prepared depth map to use with the image of `current`, or an empty
  // view for constant Z; valid until the next call. Throws InvalidArgument
  // when the exact mode meets a frame without a depth map, or a bad depth.
  PreparedDepthView select(const Frame& current);
  // The desired frame's map prepared for use with the desired image (empty
  // when the mode is constant).
  PreparedDepthView desired() const { return desired_view_; }

 private:
  DepthMode mode_;
  DepthEdgeOptions edges_;
  std::vector<float> desired_, desired_at_current_, current_, scratch_;
  PreparedDepthView desired_view_, desired_at_current_view_;
};

}  // namespace histvs
