#pragma once
// The multiple-histogram feature (docs/derivation.md [histogram], [kernel-form]): the image's active
// region is covered by gx x gy weighting windows; each window gives a
// B-spline-smoothed, weighted intensity histogram p_k and its derivative
// dp_k/dr with respect to the camera velocity.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "histvs/camera.hpp"
#include "histvs/image_view.hpp"
#include "histvs/prepared_depth.hpp"
#include "histvs/stage_options.hpp"
#include "histvs/window_layout.hpp"
#include "histvs_kernels/histogram_pass.hpp"

namespace histvs {

class HistogramGrid {
 public:
  // Validates options, camera and size; lays out the windows. Throws
  // InvalidArgument when the grid does not fit the image.
  HistogramGrid(const HistogramGridOptions& options, const CameraParameters& camera, int width, int height);
  ~HistogramGrid();
  HistogramGrid(HistogramGrid&&) noexcept;
  HistogramGrid& operator=(HistogramGrid&&) noexcept;

  // Histograms and their Jacobian for an 8-bit image, at constant depth z
  // (the paper), or with a per-pixel depth map of the image's size: a
  // prepared one (prepared_depth.hpp; what the depth modes hand the
  // features) read as it is, or a raw one (metres; 0 not measured, +inf
  // nothing there) prepared first as the exact depth mode prepares it
  // (DepthEdgeOptions' defaults, edge radius 1): docs/usage.md.
  void compute(const GreyView& image, double z);
  void compute(const GreyView& image, const PreparedDepthView& depth);
  void compute(const GreyView& image, const DepthView& raw_depth);
  // Histograms of a non-integer image (same size): for derivative checks.
  // The spline form takes its gradient from these intensities too.
  void compute(const double* intensities, std::ptrdiff_t stride, double z);

  const HistogramGridOptions& options() const { return options_; }
  const CameraParameters& camera() const { return camera_; }
  int width() const { return width_; }
  int height() const { return height_; }
  int windowCount() const { return layout_.count(); }
  int bins() const { return options_.bins; }
  const WindowLayout& layout() const { return layout_; }

  // p_k(i): windowCount() x bins; each row sums to one.
  const Eigen::MatrixXd& histograms() const { return hist_; }
  // dp_k(i)/dr: row k * bins + i, six columns (docs/derivation.md [spline-form] or [kernel-form]).
  const Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>& histogramJacobian() const { return dhist_; }
  // Sum of the window weights W_k.
  const Eigen::VectorXd& weightSums() const { return weight_sum_; }
  bool computed() const { return computed_; }

 private:
  void run(const kernels::HistogramPassInput& in);
  void finishWindow(int k, JacobianForm form);
  void checkImage(const GreyView& image) const;

  HistogramGridOptions options_;
  CameraParameters camera_;
  int width_ = 0, height_ = 0;
  WindowLayout layout_;
  std::vector<double> table_;
  std::vector<std::vector<float>> scratch_;  // one per chunk of windows run concurrently
  std::vector<double> join_;                 // the windows' halves the chunks hand over (kernels::histogramPass)
  std::vector<std::vector<int>> ended_;      // per chunk, the windows it ended
  std::vector<char> done_;                   // per window, whether a chunk finished it
  std::vector<float> prepared_, prepare_scratch_;  // a raw depth map, prepared
  Eigen::MatrixXd hist_;
  Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> dhist_;
  Eigen::VectorXd weight_sum_;
  bool computed_ = false;
};

}  // namespace histvs
