#pragma once
// The photometric baseline in the servo loop (Collewet & Marchand).
#include <vector>

#include "histvs/depth_mode.hpp"

#include "histvs/photometric.hpp"
#include "histvs/servo_feature.hpp"

namespace histvs {

struct PhotometricServoOptions {
  PhotometricOptions photometric;
  // The depth of the interaction matrix (depth_mode.hpp).
  DepthMode depth = DepthMode::constant;
  DepthEdgeOptions depth_edges;  // how the map modes prepare each map
  // Robust pixel weights: Tukey's biweight of each pixel's error, scaled by
  // the median absolute deviation (at least one grey level), so that
  // occluded or relit pixels lose their say (M-estimation, one reweighting
  // per frame). It takes the materialised path (L formed, scalar), about
  // ten times slower than the fused pass.
  bool robust = false;

  // Throws InvalidArgument naming the first bad field.
  void validate() const;
};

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
  NormalEquations robustEquations(const Frame& frame, const DepthView& depth);

  DepthSelector depth_;
  Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> L_;
  Eigen::VectorXd e_;
  std::vector<double> scratch_;
};

}  // namespace histvs
