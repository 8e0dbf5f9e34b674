#pragma once
// The histogram-grid feature in the servo loop, with the paper's law on
// rho or the bin-residual least-squares law (docs/derivation.md [l-rho], [bin-residuals]).
#include <optional>
#include <vector>

#include "histvs/depth_mode.hpp"
#include "histvs/histogram_grid.hpp"
#include "histvs/matusita.hpp"
#include "histvs/servo_feature.hpp"

namespace histvs {

enum class HistogramLaw : int {
  rho,   // e = (rho_1 .. rho_n), L = L_rho: the paper's law
  bins,  // e = bin residuals sqrt(p) - sqrt(p*), J their Jacobian: Gauss-Newton on sum rho
};

struct HistogramServoOptions {
  HistogramGridOptions grid;
  HistogramLaw law = HistogramLaw::bins;
  // Take the bin-residual Jacobian at the desired image (constant over the
  // run). Undefined for the rho law, whose L_rho vanishes at the goal.
  bool interaction_at_desired = false;
  // The depth of the interaction matrices (depth_mode.hpp).
  DepthMode depth = DepthMode::constant;
  DepthEdgeOptions depth_edges;  // how the map modes prepare each map
  // Robust window weights (bins law only): each window's rows are weighted
  // by Tukey's biweight of its Hellinger distance above the median, scaled
  // by the median absolute deviation, so that the windows an occluder or a
  // local lighting change spoils lose their say instead of steering the
  // camera (iteratively reweighted least squares, one reweighting per frame).
  bool robust = false;

  void validate() const;
};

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
