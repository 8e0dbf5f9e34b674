#include "histvs/photometric_servo_feature.hpp"

#include "histvs/histogram_grid.hpp"

namespace histvs {

PhotometricServoFeature::PhotometricServoFeature(const PhotometricServoOptions& options,
                                                 const CameraParameters& camera, int width, int height)
    : options_(options), feature_(options.photometric, camera, width, height) {}

void PhotometricServoFeature::setDesired(const Frame& desired) {
  feature_.setDesired(desired.image);
  desired_.constant_z = desired.constant_z;
  desired_depth_.clear();
  if (!desired.depth_map.empty()) {
    // Kept for the interaction at the desired image, whose depth it is.
    const DepthView& d = desired.depth_map;
    desired_depth_.resize(static_cast<std::size_t>(d.width) * d.height);
    for (int v = 0; v < d.height; ++v)
      for (int u = 0; u < d.width; ++u) desired_depth_[static_cast<std::size_t>(v) * d.width + u] = d(u, v);
    desired_.depth_map = DepthView(desired_depth_.data(), d.width, d.height);
  }
}

NormalEquations PhotometricServoFeature::evaluate(const Frame& frame, int /*iteration*/) {
  if (options_.use_depth_map) {
    const DepthView& depth = options_.photometric.interaction_at_desired ? desired_.depth_map : frame.depth_map;
    if (!depth.empty()) return feature_.normalEquations(frame.image, depth);
  }
  return feature_.normalEquations(frame.image, frame.constant_z);
}

nlohmann::json PhotometricServoFeature::describe() const {
  const PhotometricOptions& p = options_.photometric;
  return {{"type", "photometric"},
          {"gradient", toString(p.gradient)},
          {"border", p.border},
          {"interaction", p.interaction_at_desired ? "desired" : "current"},
          {"depth", options_.use_depth_map ? "map" : "constant"}};
}

}  // namespace histvs
