#include "histvs/histogram_servo_feature.hpp"

#include <algorithm>
#include <cmath>

#include "histvs/error.hpp"
#include "option_fields.hpp"
#include "robust_windows.hpp"

namespace histvs {

void HistogramServoOptions::validate() const {
  HistogramGridOptions::validate();
  fields::checkRanges(*this);
  if (law == HistogramLaw::rho && robust)
    detail::fail("Robust window weights apply to the bins law; the rho law has one row per window already.");
  if (law == HistogramLaw::rho && interaction_at_desired)
    detail::fail("The rho law has no interaction at the desired image (L_rho vanishes there); use the current one.");
}

HistogramServoFeature::HistogramServoFeature(const HistogramServoOptions& options, const CameraParameters& camera,
                                             int width, int height)
    : options_((options.validate(), options)),
      current_(options, camera, width, height),
      desired_(options, camera, width, height),
      depth_(options.depth, options.depth_edges),
      distance_(static_cast<std::size_t>(current_.windowCount())),
      scratch_(distance_.size()),
      weight_(distance_.size()) {}

void HistogramServoFeature::compute(HistogramGrid& grid, const Frame& frame, const PreparedDepthView& depth) {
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

NormalEquations HistogramServoFeature::evaluate(const Frame& frame) {
  if (!has_desired_) detail::fail("The histogram feature has no desired image: call setDesired first.");
  compute(current_, frame, depth_.select(frame));
  if (options_.law == HistogramLaw::rho)
    matusita(current_, desired_, e_, &J_);
  else
    binResiduals(current_, desired_, e_, &J_, options_.interaction_at_desired ? &desired_ : nullptr);
  // The loop records the unweighted error: sum_k rho_k over every window.
  const double error = e_.squaredNorm();
  if (options_.robust && options_.law == HistogramLaw::bins)
    detail::weighWindows(e_, J_, current_.bins(), options_.tukey_c, distance_, scratch_, weight_);
  NormalEquations ne;
  ne.H.noalias() = J_.transpose() * J_;
  ne.g.noalias() = J_.transpose() * e_;
  ne.sum_squared_error = e_.squaredNorm();
  ne.count = e_.size();
  // |e|^2 of the bin residuals is sum_k rho_k; for the rho law, sum_k rho_k.
  ne.feature_error = options_.law == HistogramLaw::rho ? e_.sum() : error;
  return ne;
}

}  // namespace histvs
