#include "histvs/depth_mode.hpp"

#include "histvs/error.hpp"

namespace histvs {

DepthSelector::DepthSelector(DepthMode mode, const DepthEdgeOptions& edges) : mode_(mode), edges_(edges) {
  edges_.validate();
}

void DepthSelector::setDesired(const Frame& desired) {
  desired_.clear();
  desired_view_ = desired_at_current_view_ = {};
  if (mode_ == DepthMode::constant) return;
  const DepthView& d = desired.depth_map;
  if (d.empty())
    detail::fail("Depth mode '", toString(mode_), "' needs the desired frame's depth map, and the frame has none.");
  desired_view_ = prepareDepthMap(d, edges_, edges_.edge_radius, desired_, scratch_);
  if (mode_ != DepthMode::desired) return;
  desired_at_current_view_ = prepareDepthMap(d, edges_, edges_.desired_edge_radius, desired_at_current_, scratch_);
}

PreparedDepthView DepthSelector::select(const Frame& current) {
  switch (mode_) {
    case DepthMode::constant:
      return {};
    case DepthMode::exact: {
      const DepthView& d = current.depth_map;
      if (d.empty()) detail::fail("Depth mode 'exact' needs each frame's depth map, and this frame has none.");
      return prepareDepthMap(d, edges_, edges_.edge_radius, current_, scratch_);
    }
    case DepthMode::desired:
      if (desired_at_current_view_.empty())
        detail::fail("Depth mode 'desired' has no desired depth map: call setDesired first.");
      return desired_at_current_view_;
  }
  return {};
}

}  // namespace histvs
