#pragma once
// The photometric baseline in the servo loop (Collewet & Marchand).
#include "histvs/depth_mode.hpp"
#include "histvs/photometric.hpp"
#include "histvs/servo_feature.hpp"

namespace histvs {

struct PhotometricServoOptions {
  PhotometricOptions photometric;
  // The depth of the interaction matrix (depth_mode.hpp).
  DepthMode depth = DepthMode::constant;
};

class PhotometricServoFeature : public ServoFeature {
 public:
  PhotometricServoFeature(const PhotometricServoOptions& options, const CameraParameters& camera, int width,
                          int height);

  void setDesired(const Frame& desired) override;
  NormalEquations evaluate(const Frame& current, int iteration) override;
  std::string name() const override { return "photometric"; }
  nlohmann::json describe() const override;

 private:
  PhotometricServoOptions options_;
  Photometric feature_;
  DepthSelector depth_;
};

}  // namespace histvs
