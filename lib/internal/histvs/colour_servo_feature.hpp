#pragma once
// Colour histograms on the intensity feature's windows (docs/derivation.md
// [colour-histograms]): the frame's colour planes, as they are (rgb) or
// turned into two chromaticity planes (rg-chromaticity, hue-saturation),
// each give a histogram grid exactly as grey levels do (histogram_grid.hpp,
// the same pass per plane); the bin residuals of every plane are stacked
// into one error, and each plane's kernel-form Jacobian into one
// interaction matrix. Brightness constancy per channel carries over to any
// per-pixel function of the channels, so the chromaticity planes move with
// the image as the channels do and take the same Jacobian
// ([chromaticity-jacobian]). A gain on the light leaves the chromaticity
// planes unchanged ([chromaticity-invariance]); the hue plane ignores an
// offset too.
#include <array>
#include <vector>

#include "histvs/depth_mode.hpp"
#include "histvs/histogram_grid.hpp"
#include "histvs/matusita.hpp"
#include "histvs/servo_feature.hpp"
#include "histvs/stage_options.hpp"
#include "histvs_kernels/chromaticity.hpp"

namespace histvs {

class ColourServoFeature : public ServoFeature {
 public:
  ColourServoFeature(const ColourServoOptions& options, const CameraParameters& camera, int width, int height);

  void setDesired(const Frame& desired) override;
  NormalEquations evaluate(const Frame& current) override;
  std::string name() const override { return "colour"; }
  const ColourServoOptions& options() const { return options_; }

  // The planes' histograms stacked: plane q's window k is row q * windows + k
  // of h (each row sums to one) and rows (q * windows + k) * bins + i of dh.
  struct Histograms {
    Eigen::MatrixXd h;
    RowsX6 dh;
  };
  // Histograms and Jacobian of a colour frame of the configured size, at
  // the prepared depth map `depth` (prepared_depth.hpp; empty: the frame's
  // constant_z); for tests.
  void compute(const Frame& frame, const PreparedDepthView& depth, Histograms& out);
  // The planes the histograms are taken of (R, G, B or the two
  // chromaticity planes) of the last frame computed; for tests and figures.
  GreyView plane(int q) const;

 private:
  void computeGrids(const Frame& frame, const PreparedDepthView& depth, std::vector<HistogramGrid>& grids);
  static void stack(const std::vector<HistogramGrid>& grids, Histograms& out);

  ColourServoOptions options_;
  int width_, height_;
  std::vector<HistogramGrid> current_, desired_;
  std::array<std::vector<std::uint8_t>, 2> chroma_;
  std::array<GreyView, 3> planes_;
  DepthSelector depth_;
  bool has_desired_ = false;
  Histograms cur_, des_;
  std::vector<double> distance_, scratch_, weight_;
  Eigen::VectorXd e_;
  RowsX6 J_;
};

}  // namespace histvs
