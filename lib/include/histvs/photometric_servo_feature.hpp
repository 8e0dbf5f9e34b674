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
  // per frame; docs/derivation.md [robust-pixels]). The vectorised
  // implementation runs fused passes that never form L: a check that the
  // last frame's median and MAD still hold (docs/derivation.md
  // [robust-scale-check]), the errors' histogram only when they do not, then
  // the weighted normal equations (docs/benchmarks.md has their cost).
  // Implementation::scalar forms L and e in double, the definition as
  // written.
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
  NormalEquations robustEquations(const Frame& frame, const PreparedDepthView& depth);

  DepthSelector depth_;
  RobustScaleCarry carry_;  // the robust pass's scale, from one frame to the next
  // The scalar robust path's L, e and median scratch.
  Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> L_;
  Eigen::VectorXd e_;
  std::vector<double> scratch_;
};

}  // namespace histvs
