#pragma once
// histvs's multiple-histogram feature as a ViSP visual feature, for vpServo
// loops: s is the vector of square-rooted bin values sqrt(p_k(i) + eps) of
// every window k and bin i (dimension grid_x * grid_y * bins), s - s* the
// bin residuals, and interaction() their kernel-form Jacobian
// (docs/derivation.md [bin-residuals], [bin-jacobian], [kernel-form]).
// Drive it like vpFeatureLuminance:
//
//   vpFeatureHistogramGrid s, s_star;
//   s.init(I.getHeight(), I.getWidth(), Z);  s.setCameraParameters(cam);  s.buildFrom(I);
//   s_star.init(...);  s_star.setCameraParameters(cam);  s_star.buildFrom(Id);
//   vpServo task;  task.setServo(vpServo::EYEINHAND_CAMERA);
//   task.setInteractionMatrixType(vpServo::CURRENT);  // or DESIRED
//   task.addFeature(s, s_star);
//
// It lives in the global namespace with ViSP's vp prefix, as ViSP's features do.
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>
#include <visp3/visual_features/vpBasicFeature.h>

#include <memory>

#include "histvs/histogram_grid.hpp"

class vpFeatureHistogramGrid : public vpBasicFeature {
 public:
  // histvs's default: 5 x 5 cos^2 windows, 16 bins, the kernel-form Jacobian.
  vpFeatureHistogramGrid();
  explicit vpFeatureHistogramGrid(const histvs::HistogramGridOptions& options);
  vpFeatureHistogramGrid(const vpFeatureHistogramGrid&) = delete;
  vpFeatureHistogramGrid& operator=(const vpFeatureHistogramGrid&) = delete;
  ~vpFeatureHistogramGrid() override;

  // The image size and the constant depth of the interaction (as
  // vpFeatureLuminance::init). Throws histvs::InvalidArgument on a bad size
  // or depth, or a grid that does not fit the image.
  void init(unsigned int height, unsigned int width, double Z);
  void init() override;
  void setCameraParameters(const vpCameraParameters& cam);
  // Windows, bins, Jacobian form and the rest (histvs/histogram_grid.hpp);
  // call init again afterwards if the image size is already set.
  void setOptions(const histvs::HistogramGridOptions& options);
  const histvs::HistogramGridOptions& options() const { return options_; }
  void set_Z(double Z);
  double get_Z() const { return Z_; }

  // Histograms and their Jacobian at this image (constant depth Z).
  void buildFrom(const vpImage<unsigned char>& I);
  // The same with a per-pixel depth map (metres, same size).
  void buildFrom(const vpImage<unsigned char>& I, const vpImage<float>& depth);

  // s - s*: the bin residuals. s_star must be a vpFeatureHistogramGrid of
  // the same configuration, built from the desired image.
  vpColVector error(const vpBasicFeature& s_star, unsigned int select = FEATURE_ALL) override;
  // d s / d v, dimension_s() x 6.
  vpMatrix interaction(unsigned int select = FEATURE_ALL) override;
  void print(unsigned int select = FEATURE_ALL) const override;
  vpFeatureHistogramGrid* duplicate() const override;
  // Draws the windows' outlines (the cells of the grid).
  void display(const vpCameraParameters& cam, const vpImage<unsigned char>& I, const vpColor& color = vpColor::green,
               unsigned int thickness = 1) const override;
  void display(const vpCameraParameters& cam, const vpImage<vpRGBa>& I, const vpColor& color = vpColor::green,
               unsigned int thickness = 1) const override;

  // The histograms and Jacobian of the last buildFrom.
  const histvs::HistogramGrid& grid() const;

 private:
  void layout();
  void fill();

  histvs::HistogramGridOptions options_;
  vpCameraParameters cam_;
  bool has_camera_ = false;
  unsigned int height_ = 0, width_ = 0;
  double Z_ = 1.0;
  std::unique_ptr<histvs::HistogramGrid> grid_;
  vpMatrix L_;
};
