#pragma once
// Gradient-orientation histograms per window (docs/derivation.md
// [orientation-histogram]): each window of the grid gives the histogram of
// its pixels' gradient angles, weighted by the window and by the gradient
// magnitude, binned smoothly over the circle; the error is the Matusita
// bin residuals against the desired image's, as for intensities. A gain
// and an offset of the grey levels leave these histograms unchanged, and a
// smooth lighting gradient barely moves them. The interaction comes in two
// forms: through the image's second derivatives (spline), or with the
// derivative moved onto the window weights (kernel, the default), which
// needs only first derivatives ([orientation-kernel-form]).
#include <vector>

#include "histvs/camera.hpp"
#include "histvs/depth_mode.hpp"
#include "histvs/histogram_grid.hpp"
#include "histvs/matusita.hpp"
#include "histvs/servo_feature.hpp"
#include "histvs/stage_options.hpp"
#include "histvs/window_layout.hpp"
#include "histvs_kernels/orientation_pass.hpp"

namespace histvs {

class OrientationServoFeature : public ServoFeature {
 public:
  OrientationServoFeature(const OrientationServoOptions& options, const CameraParameters& camera, int width,
                          int height);

  void setDesired(const Frame& desired) override;
  NormalEquations evaluate(const Frame& current) override;
  std::string name() const override { return "orientation"; }
  const OrientationServoOptions& options() const { return options_; }

  // Histograms h_k(j) (windows x bins, each row sums to one, or is zero for
  // a window without any gradient) and their Jacobian (row k * bins + j) of
  // the last frame computed, current or desired. An image with no gradient
  // in any window throws InvalidArgument.
  struct Histograms {
    Eigen::MatrixXd h;
    RowsX6 dh;
  };
  const Histograms& current() const { return current_; }
  const Histograms& desired() const { return desired_; }
  // Histograms and Jacobian of any image of the configured size, with a
  // prepared depth map (prepared_depth.hpp) or none (z); for tests.
  void compute(const GreyView& image, const PreparedDepthView& depth, double z, Histograms& out);
  void compute(const double* intensities, std::ptrdiff_t stride, double z, Histograms& out);

 private:
  void run(const kernels::OrientationPassInput& in, Histograms& out);

  OrientationServoOptions options_;
  CameraParameters camera_;
  int width_, height_;
  WindowLayout layout_;
  DepthSelector depth_;
  std::vector<double> table_;
  std::vector<float> scratch_floats_;
  Histograms current_, desired_;
  bool has_desired_ = false;
  std::vector<double> distance_, scratch_, weight_;
  Eigen::VectorXd e_;
  RowsX6 J_;
};

}  // namespace histvs
