#pragma once
// The histogram-grid feature in the servo loop, with the paper's law on
// rho or the bin-residual least-squares law (docs/derivation.md [l-rho], [bin-residuals]).
#include <optional>
#include <vector>

#include "histvs/depth_mode.hpp"
#include "histvs/histogram_grid.hpp"
#include "histvs/matusita.hpp"
#include "histvs/servo_feature.hpp"
#include "histvs/stage_options.hpp"

namespace histvs {

class HistogramServoFeature : public ServoFeature {
 public:
  HistogramServoFeature(const HistogramServoOptions& options, const CameraParameters& camera, int width, int height);

  void setDesired(const Frame& desired) override;
  NormalEquations evaluate(const Frame& current) override;
  std::string name() const override { return "histogram"; }
  const HistogramServoOptions& options() const { return options_; }

  const HistogramGrid& current() const { return current_; }
  const HistogramGrid& desired() const { return desired_; }

 private:
  static void compute(HistogramGrid& grid, const Frame& frame, const PreparedDepthView& depth);

  HistogramServoOptions options_;
  HistogramGrid current_, desired_;

  DepthSelector depth_;
  bool has_desired_ = false;
  std::vector<double> distance_, scratch_, weight_;
  Eigen::VectorXd e_;
  RowsX6 J_;
};

}  // namespace histvs
