#pragma once
// How close an analytic interaction matrix is to what camera motion really
// does: the histogram Jacobians against central finite differences of
// images re-rendered at poses displaced along each of the six axes.
#include <array>
#include <functional>
#include <memory>
#include <opencv2/core/mat.hpp>

#include "histvs/depth_mode.hpp"
#include "histvs/histogram_grid.hpp"
#include "histvs/matusita.hpp"
#include "histvs/photometric.hpp"
#include "histvs_sim/render/scene_renderer.hpp"

namespace histvs::sim {

struct FidelityCase {
  // The scene, planar or ray-cast; shared, so cases copy cheaply.
  std::shared_ptr<SceneRenderer> renderer;
  CameraParameters camera;
  int width = 320, height = 240;
  double distance_m = 0.8;      // desired camera to plane
  Pose cdMc = Pose::Identity();  // where the derivative is taken
  // Gaussian pre-filter of every rendered image (pixels; 0: none).
  double prefilter_sigma = 0;
  // Finite-difference step per axis, as the mean image motion it causes (pixels).
  double step_pixels = 4;
  // Depth given to the feature: the desired distance (constant, the
  // paper), the exact map of the view at cdMc, or the map of the desired view.
  DepthMode depth = DepthMode::constant;
  // How the map modes prepare the map, as the features do (depth_mode.hpp).
  DepthEdgeOptions depth_edges;
};

struct AxisFidelity {
  double cosine = 0;      // between the analytic and finite-difference columns
  double norm_ratio = 0;  // |analytic| / |finite difference|
};

struct FidelityReport {
  std::array<AxisFidelity, 6> dp;    // dp/dr, all windows and bins
  std::array<AxisFidelity, 6> bins;  // bin-residual Jacobian against the desired view
  // Over all six axes at once, each column scaled by its step: the
  // predicted against the actual change of the bin residuals.
  AxisFidelity overall_dp, overall_bins;
};

FidelityReport measureFidelity(const FidelityCase& c, const HistogramGridOptions& options);

// The same for any windowed histogram feature: `compute` turns a rendered
// image (and its depth, as the case's depth mode prepares it with `edges`;
// empty for constant depth) into histograms (windows x bins) and their
// Jacobian (row k * bins + i); the bin residuals use sqrt(h + sqrt_epsilon).
using HistogramFunction =
    std::function<void(const cv::Mat& image, const PreparedDepthView& depth, Eigen::MatrixXd& h, RowsX6& dh)>;
FidelityReport measureHistogramFidelity(const FidelityCase& c, const HistogramFunction& compute, double sqrt_epsilon,
                                        const DepthEdgeOptions& edges = {});
// The same for features that read the whole frame: `compute` gets the
// rendered frame, its colour planes included when the scene is colour (each
// plane pre-filtered as the image is), and the depth the case's mode gives.
using FrameHistogramFunction =
    std::function<void(const Frame& frame, const PreparedDepthView& depth, Eigen::MatrixXd& h, RowsX6& dh)>;
FidelityReport measureFrameHistogramFidelity(const FidelityCase& c, const FrameHistogramFunction& compute,
                                             double sqrt_epsilon, const DepthEdgeOptions& edges = {});

// The photometric interaction L_I (docs/derivation.md [luminance-interaction]) at cdMc against central
// differences of the rendered images: per axis and over all six axes.
struct PhotometricFidelity {
  std::array<AxisFidelity, 6> axis;
  AxisFidelity overall;
};
PhotometricFidelity measurePhotometricFidelity(const FidelityCase& c, const PhotometricOptions& options);

}  // namespace histvs::sim
