#pragma once
// The photometric baseline in the servo loop (Collewet & Marchand).
#include <vector>

#include "histvs/depth_mode.hpp"

#include "histvs/photometric.hpp"
#include "histvs/servo_feature.hpp"
#include "histvs/stage_options.hpp"

namespace histvs {

class PhotometricServoFeature : public ServoFeature {
 public:
  PhotometricServoFeature(const PhotometricServoOptions& options, const CameraParameters& camera, int width,
                          int height);

  void setDesired(const Frame& desired) override;
  NormalEquations evaluate(const Frame& current) override;
  std::string name() const override { return "photometric"; }
  const PhotometricServoOptions& options() const { return options_; }

 private:
  PhotometricServoOptions options_;
  Photometric feature_;
  NormalEquations robustEquations(const Frame& frame, const PreparedDepthView& depth);

  DepthSelector depth_;
  RobustScaleCarry carry_;  // the robust pass's scale, from one frame to the next
  // The scalar robust path's L, e and median scratch.
  Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> L_;
  Eigen::VectorXd e_;
  std::vector<double> scratch_;
};

}  // namespace histvs
