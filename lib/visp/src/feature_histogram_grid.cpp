#include "histvs/visp/feature_histogram_grid.hpp"

#include <visp3/core/vpDisplay.h>

#include <cmath>
#include <iostream>

#include "histvs/error.hpp"
#include "histvs/visp/conversions.hpp"

vpFeatureHistogramGrid::vpFeatureHistogramGrid() : vpFeatureHistogramGrid(histvs::HistogramGridOptions{}) {}

vpFeatureHistogramGrid::vpFeatureHistogramGrid(const histvs::HistogramGridOptions& options) : options_(options) {
  options_.validate();
  nbParameters = 1;
  dim_s = 0;
  flags = nullptr;
  init();
}

vpFeatureHistogramGrid::~vpFeatureHistogramGrid() = default;

void vpFeatureHistogramGrid::init() {
  if (flags == nullptr) flags = new bool[nbParameters];
  for (unsigned int i = 0; i < nbParameters; ++i) flags[i] = false;
}

void vpFeatureHistogramGrid::init(unsigned int height, unsigned int width, double Z) {
  init();
  height_ = height;
  width_ = width;
  set_Z(Z);
  layout();
}

void vpFeatureHistogramGrid::setCameraParameters(const vpCameraParameters& cam) {
  cam_ = cam;
  has_camera_ = true;
  layout();
}

void vpFeatureHistogramGrid::setOptions(const histvs::HistogramGridOptions& options) {
  options.validate();
  options_ = options;
  layout();
}

void vpFeatureHistogramGrid::set_Z(double Z) {
  if (!(std::isfinite(Z) && Z > 0)) histvs::detail::fail("The constant depth Z must be finite and positive, got ", Z, ".");
  Z_ = Z;
  flags[0] = true;
}

// Lays the windows out once the size and the camera are both known.
void vpFeatureHistogramGrid::layout() {
  grid_.reset();
  dim_s = 0;
  if (width_ == 0 || height_ == 0 || !has_camera_) return;
  grid_ = std::make_unique<histvs::HistogramGrid>(options_, histvs::visp::cameraParameters(cam_),
                                                  static_cast<int>(width_), static_cast<int>(height_));
  dim_s = static_cast<unsigned int>(grid_->windowCount() * grid_->bins());
  s.resize(dim_s);
  L_.resize(dim_s, 6);
}

const histvs::HistogramGrid& vpFeatureHistogramGrid::grid() const {
  if (!grid_) histvs::detail::fail("vpFeatureHistogramGrid: call init(height, width, Z) and setCameraParameters first.");
  return *grid_;
}

void vpFeatureHistogramGrid::buildFrom(const vpImage<unsigned char>& I) {
  grid();
  grid_->compute(histvs::visp::view(I), Z_);
  fill();
}

void vpFeatureHistogramGrid::buildFrom(const vpImage<unsigned char>& I, const vpImage<float>& depth) {
  grid();
  grid_->compute(histvs::visp::view(I), histvs::visp::depthView(depth));
  fill();
}

// s = sqrt(p + eps) and its Jacobian dp/dv / (2 sqrt(p + eps))
// (docs/derivation.md [bin-residuals], [bin-jacobian]).
void vpFeatureHistogramGrid::fill() {
  const Eigen::MatrixXd& p = grid_->histograms();
  const auto& dp = grid_->histogramJacobian();
  const double eps = options_.sqrt_epsilon;
  const int bins = grid_->bins();
  for (int k = 0; k < grid_->windowCount(); ++k)
    for (int i = 0; i < bins; ++i) {
      const unsigned int row = static_cast<unsigned int>(k * bins + i);
      const double root = std::sqrt(p(k, i) + eps);
      s[row] = root;
      for (unsigned int j = 0; j < 6; ++j) L_[row][j] = dp(row, static_cast<int>(j)) / (2 * root);
    }
}

vpColVector vpFeatureHistogramGrid::error(const vpBasicFeature& s_star, unsigned int) {
  const auto* desired = dynamic_cast<const vpFeatureHistogramGrid*>(&s_star);
  if (desired == nullptr)
    histvs::detail::fail("vpFeatureHistogramGrid::error needs a vpFeatureHistogramGrid as the desired feature.");
  if (desired->dim_s != dim_s || dim_s == 0)
    histvs::detail::fail("vpFeatureHistogramGrid::error: the desired feature has dimension ", desired->dim_s,
                         " and this one ", dim_s, "; build both with the same options and image size.");
  vpColVector e(dim_s);
  for (unsigned int i = 0; i < dim_s; ++i) e[i] = s[i] - desired->s[i];
  return e;
}

vpMatrix vpFeatureHistogramGrid::interaction(unsigned int) {
  grid();
  if (!grid_->computed()) histvs::detail::fail("vpFeatureHistogramGrid::interaction: call buildFrom first.");
  return L_;
}

void vpFeatureHistogramGrid::print(unsigned int) const {
  std::cout << "vpFeatureHistogramGrid: " << options_.grid_x << " x " << options_.grid_y << " "
            << histvs::toString(options_.window) << " windows, " << options_.bins << " bins, "
            << histvs::toString(options_.jacobian) << "-form Jacobian, Z = " << Z_ << ", dimension " << dim_s << "\n";
}

vpFeatureHistogramGrid* vpFeatureHistogramGrid::duplicate() const {
  auto* f = new vpFeatureHistogramGrid(options_);
  if (has_camera_) f->setCameraParameters(cam_);
  if (width_ > 0) f->init(height_, width_, Z_);
  return f;
}

namespace {

template <class Image>
void drawWindows(const histvs::HistogramGrid* grid, const Image& I, const vpColor& color, unsigned int thickness) {
  if (grid == nullptr) return;
  for (const histvs::kernels::Window& w : grid->layout().windows())
    vpDisplay::displayRectangle(I, vpImagePoint(w.v_begin, w.u_begin), vpImagePoint(w.v_end - 1, w.u_end - 1), color,
                                false, thickness);
}

}  // namespace

void vpFeatureHistogramGrid::display(const vpCameraParameters&, const vpImage<unsigned char>& I, const vpColor& color,
                                     unsigned int thickness) const {
  drawWindows(grid_.get(), I, color, thickness);
}

void vpFeatureHistogramGrid::display(const vpCameraParameters&, const vpImage<vpRGBa>& I, const vpColor& color,
                                     unsigned int thickness) const {
  drawWindows(grid_.get(), I, color, thickness);
}
