#include "histvs/photometric_servo_feature.hpp"

#include "histvs/histogram_grid.hpp"

namespace histvs {

PhotometricServoFeature::PhotometricServoFeature(const PhotometricServoOptions& options,
                                                 const CameraParameters& camera, int width, int height)
    : options_(options), feature_(options.photometric, camera, width, height), depth_(options.depth) {}

void PhotometricServoFeature::setDesired(const Frame& desired) {
  feature_.setDesired(desired.image);
  depth_.setDesired(desired);
}

NormalEquations PhotometricServoFeature::evaluate(const Frame& frame, int /*iteration*/) {
  // The interaction at the desired image takes that image's own depth in
  // both map modes.
  const DepthView depth = options_.photometric.interaction_at_desired ? depth_.desired() : depth_.select(frame);
  if (depth.empty()) return feature_.normalEquations(frame.image, frame.constant_z);
  return feature_.normalEquations(frame.image, depth);
}

nlohmann::json PhotometricServoFeature::describe() const {
  const PhotometricOptions& p = options_.photometric;
  return {{"type", "photometric"},
          {"gradient", toString(p.gradient)},
          {"border", p.border},
          {"interaction", p.interaction_at_desired ? "desired" : "current"},
          {"depth", toString(options_.depth)}};
}

}  // namespace histvs
