#include "histvs/depth_mode.hpp"

#include "histvs/error.hpp"

namespace histvs {

void DepthSelector::setDesired(const Frame& desired) {
  desired_.clear();
  desired_view_ = {};
  if (mode_ == DepthMode::constant) return;
  const DepthView& d = desired.depth_map;
  if (d.empty())
    detail::fail("Depth mode '", toString(mode_), "' needs the desired frame's depth map, and the frame has none.");
  desired_.resize(static_cast<std::size_t>(d.width) * d.height);
  for (int v = 0; v < d.height; ++v)
    for (int u = 0; u < d.width; ++u) desired_[static_cast<std::size_t>(v) * d.width + u] = d(u, v);
  desired_view_ = DepthView(desired_.data(), d.width, d.height);
}

DepthView DepthSelector::select(const Frame& current) const {
  switch (mode_) {
    case DepthMode::constant: return {};
    case DepthMode::exact:
      if (current.depth_map.empty())
        detail::fail("Depth mode 'exact' needs each frame's depth map, and this frame has none.");
      return current.depth_map;
    case DepthMode::desired:
      if (desired_view_.empty()) detail::fail("Depth mode 'desired' has no desired depth map: call setDesired first.");
      return desired_view_;
  }
  return {};
}

}  // namespace histvs
