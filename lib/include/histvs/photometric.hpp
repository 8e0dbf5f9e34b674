#pragma once
// The photometric baseline (Collewet & Marchand, T-RO 2011; docs/derivation.md [photometric-error]):
// the feature is the image itself, e = I - I* over the pixels inside the
// border, with the luminance interaction L_I of docs/derivation.md [luminance-interaction].
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "histvs/camera.hpp"
#include "histvs/image_view.hpp"
#include "histvs/normal_equations.hpp"
#include "histvs/pose.hpp"
#include "histvs/prepared_depth.hpp"
#include "histvs/stage_options.hpp"
#include "histvs_kernels/photometric_pass.hpp"

namespace histvs {

// The median and MAD of the errors (kernels::TukeyScale), carried from one
// frame to the next by a caller that evaluates a sequence. The robust pass
// first checks whether this frame's errors have exactly the carried median
// and MAD (docs/derivation.md [robust-scale-check]: one pass of counts
// instead of the errors' histogram), and builds the histogram only when they
// do not. The normal equations are the same to the bit either way; a carried
// scale that no image could have (not integers, out of range) is only never
// confirmed.
struct RobustScaleCarry {
  std::optional<kernels::TukeyScale> scale;  // the last frame's; none before the first
  long frames = 0;                           // frames evaluated with this carry
  long held = 0;                             // of which the carried scale held
};

class Photometric {
 public:
  Photometric(const PhotometricOptions& options, const CameraParameters& camera, int width, int height);

  // Keeps a copy of the desired image, so the caller's buffer may change.
  void setDesired(const GreyView& desired);
  bool hasDesired() const { return !desired_.empty(); }

  // H = L^T L and g = L^T e accumulated in one pass, never forming L. The
  // depth is a constant z, a prepared map (prepared_depth.hpp) read as it is,
  // or a raw map (metres; 0 not measured, +inf nothing there) prepared first
  // as the exact depth mode prepares it for this feature (the edge radius
  // widened to the gradient filter's reach, [photometric-edge]): here and in
  // robustNormalEquations and interaction (docs/usage.md).
  NormalEquations normalEquations(const GreyView& current, double z) const;
  NormalEquations normalEquations(const GreyView& current, const PreparedDepthView& depth) const;
  NormalEquations normalEquations(const GreyView& current, const DepthView& raw_depth) const;

  // The Tukey-weighted normal equations of docs/derivation.md
  // [robust-pixels], never forming L either: the errors' histogram gives
  // their median and MAD, then one pass accumulates H = sum w L_I^T L_I,
  // g = sum w e L_I^T (histvs_kernels/photometric_pass.hpp).
  // sum_squared_error stays unweighted. With a carry (not null), the scale is
  // checked first and the carry then holds this frame's.
  NormalEquations robustNormalEquations(const GreyView& current, double z, RobustScaleCarry* carry = nullptr) const;
  NormalEquations robustNormalEquations(const GreyView& current, const PreparedDepthView& depth,
                                        RobustScaleCarry* carry = nullptr) const;
  NormalEquations robustNormalEquations(const GreyView& current, const DepthView& raw_depth,
                                        RobustScaleCarry* carry = nullptr) const;

  // L (N x 6) and e (N) materialised, in raster order inside the border.
  void interaction(const GreyView& current, double z, Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>& L,
                   Eigen::VectorXd& e) const;
  void interaction(const GreyView& current, const PreparedDepthView& depth,
                   Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>& L, Eigen::VectorXd& e) const;
  void interaction(const GreyView& current, const DepthView& raw_depth,
                   Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>& L, Eigen::VectorXd& e) const;

  // A raw map prepared as the overloads above prepare it, into `buffer`.
  PreparedDepthView prepare(const DepthView& raw_depth, std::vector<float>& buffer) const;

  const PhotometricOptions& options() const { return options_; }

 private:
  kernels::PhotometricPassInput input(const GreyView& current) const;
  // The pass input with a prepared depth map of the image's size.
  kernels::PhotometricPassInput input(const GreyView& current, const PreparedDepthView& depth) const;

  PhotometricOptions options_;
  CameraParameters camera_;
  int width_, height_;
  std::vector<std::uint8_t> desired_;
};

}  // namespace histvs
