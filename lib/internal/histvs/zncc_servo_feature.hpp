#pragma once
// A finishing stage that does not assume brightness constancy: the
// zero-mean normalised photometric error per tile (docs/derivation.md
// [zncc-error]). Each tile of the image is compared after removing its own
// mean (or plane, [zncc-plane]) and scaling by its own standard deviation,
// in the current image and in the desired one, so that a change of gain and
// offset, and with the plane a smooth lighting gradient, leave the error
// unchanged. Its normal equations come from one pass of per-tile sums
// (histvs_kernels/zncc_pass.hpp), without forming L.
#include <cstdint>
#include <vector>

#include "histvs/camera.hpp"
#include "histvs/depth_mode.hpp"
#include "histvs/servo_feature.hpp"
#include "histvs/stage_options.hpp"
#include "histvs_kernels/zncc_pass.hpp"

namespace histvs {

class ZnccServoFeature : public ServoFeature {
 public:
  ZnccServoFeature(const ZnccServoOptions& options, const CameraParameters& camera, int width, int height);

  void setDesired(const Frame& desired) override;
  NormalEquations evaluate(const Frame& current) override;
  std::string name() const override { return "zncc"; }
  const ZnccServoOptions& options() const { return options_; }
  // Tiles that took part in the last evaluation.
  int activeTiles() const { return active_; }

 private:
  // Each active tile's fit of the basis to either image and its spread.
  struct TileFit {
    Eigen::Vector3d current, desired;
    double sigma = 0, sigma_desired = 0;
  };
  // From sums_: each active tile's equations and fit.
  void tileEquations();
  // masked_ = the image with the outlying pixels of [robust-tile-pixels] set to 0.
  void maskOutlyingPixels(const GreyView& image);

  ZnccServoOptions options_;
  CameraParameters camera_;
  int width_, height_;
  std::vector<kernels::Tile> tiles_;
  DepthSelector depth_;
  std::vector<std::uint8_t> desired_;
  std::vector<double> sums_;
  // Each active tile's share of the normal equations, kept for the robust
  // weights that need every tile's distance first.
  std::vector<Matrix6d> tile_H_;
  std::vector<Vector6d> tile_g_;
  std::vector<TileFit> tile_fit_;
  std::vector<int> tile_index_;  // the tile of each active one
  std::vector<double> tile_error_, tile_count_, distance_, scratch_, weight_;
  std::vector<std::uint8_t> masked_;
  std::vector<float> residual_;
  std::vector<std::uint32_t> scratch_pixels_;  // the keys the median and MAD select among
  std::vector<int> residual_pixel_;  // the pixel (v width + u) of each residual
  int active_ = 0;
};

}  // namespace histvs
