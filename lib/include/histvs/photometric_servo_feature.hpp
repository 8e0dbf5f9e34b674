#pragma once
// The photometric baseline in the servo loop (Collewet & Marchand).
#include "histvs/photometric.hpp"
#include "histvs/servo_feature.hpp"

namespace histvs {

struct PhotometricServoOptions {
  PhotometricOptions photometric;
  bool use_depth_map = false;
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
  Frame desired_;
  std::vector<float> desired_depth_;
};

}  // namespace histvs
