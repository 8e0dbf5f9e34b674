#pragma once
// Mutual information between the current and the desired image, with its
// gradient and Hessian with respect to the camera pose (Dame & Marchand,
// "Mutual information-based visual servoing", IEEE T-RO 27(5), 2011;
// docs/derivation.md section 13): a joint intensity histogram smoothed by
// B-splines, MI in nats, G = dMI/dr through the image gradient (or the
// kernel-gradient form), and H, taken at the desired image (the paper's
// approximation, constant over a run) or at the current one.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "histvs/camera.hpp"
#include "histvs/image_view.hpp"
#include "histvs/names.hpp"
#include "histvs/pose.hpp"
#include "histvs/prepared_depth.hpp"
#include "histvs/stage_options.hpp"
#include "histvs/window_layout.hpp"
#include "histvs_kernels/joint_histogram.hpp"

namespace histvs {

// MI, its gradient and its Hessian at one image (sums over the windows).
struct MiDerivatives {
  double mi = 0;
  Vector6d gradient = Vector6d::Zero();
  Matrix6d hessian = Matrix6d::Zero();
};

class MutualInformation {
 public:
  MutualInformation(const MutualInformationOptions& options, const CameraParameters& camera, int width, int height);

  // Keeps a copy of the desired image, its own MI (the maximum the servo
  // aims at) and, in the desired mode, the Hessian there.
  // depth: the desired image's prepared depth map (prepared_depth.hpp: the
  // depth modes make them), or empty for the constant z.
  void setDesired(const GreyView& desired, const PreparedDepthView& depth, double z);
  bool hasDesired() const { return !desired_.empty(); }

  // MI of the current image against the desired one, G and H (depth: the
  // prepared map to use, or empty for the constant z).
  const MiDerivatives& evaluate(const GreyView& current, const PreparedDepthView& depth, double z);
  // The same for non-integer intensities (same size, stride width), with
  // L_I from a fixed 8-bit image and H taken at these intensities whatever
  // the mode: for derivative checks.
  const MiDerivatives& evaluate(const double* intensities, const GreyView& gradient_image, double z);

  // MI of the desired image with itself.
  double desiredMi() const { return desired_mi_; }
  // The Hessian kept from setDesired (desired mode).
  const Matrix6d& desiredHessian() const { return desired_hessian_; }
  // The last evaluation's sums P and D (kernels/joint_histogram.hpp), per
  // window: (Nc + 2)^2 bins row-major (current bin, desired bin), then
  // their six derivatives; divided by the window's total (the sum of P)
  // they are p_ij and dp_ij/dr.
  const std::vector<double>& table() const { return table_; }
  int windowCount() const { return layout_.count(); }
  const MutualInformationOptions& options() const { return options_; }

 private:
  kernels::JointHistogramInput input(const GreyView& current, const PreparedDepthView& depth, double z) const;
  // MI and G from the table of `in`, and H when asked.
  void reduce(kernels::JointHistogramInput in, bool with_hessian, MiDerivatives& out);
  void pass(const kernels::JointHistogramInput& in, double* table) const;

  MutualInformationOptions options_;
  CameraParameters camera_;
  int width_, height_;
  WindowLayout layout_;
  std::vector<std::uint8_t> desired_;
  std::vector<float> desired_depth_;
  std::vector<double> table_, spline_table_, weights_, curvature_;
  double desired_mi_ = 0;
  Matrix6d desired_hessian_ = Matrix6d::Zero();
  MiDerivatives result_;
};

}  // namespace histvs
