#include "histvs/histogram_servo_feature.hpp"

#include <algorithm>
#include <cmath>

#include "histvs/error.hpp"

namespace histvs {

std::string toString(HistogramLaw law) { return law == HistogramLaw::rho ? "rho" : "bins"; }

void HistogramServoOptions::validate() const {
  grid.validate();
  if (law == HistogramLaw::rho && robust)
    detail::fail("Robust window weights apply to the bins law; the rho law has one row per window already.");
  if (law == HistogramLaw::rho && interaction_at_desired)
    detail::fail("The rho law has no interaction at the desired image (L_rho vanishes there); use the current one.");
}

HistogramServoFeature::HistogramServoFeature(const HistogramServoOptions& options, const CameraParameters& camera,
                                             int width, int height)
    : options_((options.validate(), options)),
      current_(options.grid, camera, width, height),
      desired_(options.grid, camera, width, height),
      depth_(options.depth, options.depth_edges),
      distance_(static_cast<std::size_t>(current_.windowCount())),
      scratch_(distance_.size()) {}

void HistogramServoFeature::compute(HistogramGrid& grid, const Frame& frame, const DepthView& depth) {
  if (depth.empty())
    grid.compute(frame.image, frame.constant_z);
  else
    grid.compute(frame.image, depth);
}

void HistogramServoFeature::setDesired(const Frame& desired) {
  depth_.setDesired(desired);
  // In both map modes the desired image's own depth is its exact one.
  compute(desired_, desired, depth_.desired());
  has_desired_ = true;
}

NormalEquations HistogramServoFeature::evaluate(const Frame& frame, int /*iteration*/) {
  if (!has_desired_) detail::fail("The histogram feature has no desired image: call setDesired first.");
  compute(current_, frame, depth_.select(frame));
  if (options_.law == HistogramLaw::rho)
    matusita(current_, desired_, e_, &J_);
  else
    binResiduals(current_, desired_, e_, &J_, options_.interaction_at_desired ? &desired_ : nullptr);
  // The loop records the unweighted error: sum_k rho_k over every window.
  const double error = e_.squaredNorm();
  if (options_.robust && options_.law == HistogramLaw::bins) reweight();
  NormalEquations ne;
  ne.H.noalias() = J_.transpose() * J_;
  ne.g.noalias() = J_.transpose() * e_;
  ne.sum_squared_error = e_.squaredNorm();
  ne.count = e_.size();
  // |e|^2 of the bin residuals is sum_k rho_k; for the rho law, sum_k rho_k.
  ne.feature_error = options_.law == HistogramLaw::rho ? e_.sum() : error;
  return ne;
}

void HistogramServoFeature::reweight() {
  const int bins = current_.bins();
  const std::size_t n = distance_.size();
  for (std::size_t k = 0; k < n; ++k)
    distance_[k] = e_.segment(static_cast<Eigen::Index>(k) * bins, bins).norm();
  auto median = [&](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n / 2), v.end());
    return v[n / 2];
  };
  scratch_ = distance_;
  const double med = median(scratch_);
  for (std::size_t k = 0; k < n; ++k) scratch_[k] = std::abs(distance_[k] - med);
  // 1.4826 MAD estimates a normal spread; the floor keeps windows that are
  // all alike (a clean view) from being cut on noise.
  const double spread = std::max(1.4826 * median(scratch_), 0.1 * med + 1e-9);
  constexpr double kTukey = 4.685;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = std::max(0.0, distance_[k] - med) / (kTukey * spread);
    const double w = r < 1 ? (1 - r * r) * (1 - r * r) : 0.0;
    const double root = std::sqrt(w);
    const auto rows = static_cast<Eigen::Index>(k) * bins;
    e_.segment(rows, bins) *= root;
    J_.middleRows(rows, bins) *= root;
  }
}

std::string HistogramServoFeature::name() const { return "histogram"; }

nlohmann::json HistogramServoFeature::describe() const {
  const HistogramGridOptions& g = options_.grid;
  return {{"type", "histogram"},
          {"grid", {g.grid_x, g.grid_y}},
          {"bins", g.bins},
          {"spline_order", g.spline_order},
          {"window", toString(g.window)},
          {"gaussian_sigma", g.gaussian_sigma},
          {"jacobian", toString(g.jacobian)},
          {"gradient", toString(g.gradient)},
          {"border", g.effectiveBorder()},
          {"sqrt_epsilon", g.sqrt_epsilon},
          {"threads", g.threads},
          {"law", toString(options_.law)},
          {"interaction", options_.interaction_at_desired ? "desired" : "current"},
          {"depth", toString(options_.depth)},
          {"robust", options_.robust}};
}

}  // namespace histvs
