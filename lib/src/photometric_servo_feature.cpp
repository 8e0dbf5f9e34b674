#include "histvs/photometric_servo_feature.hpp"

#include <algorithm>
#include <cmath>

#include "histvs/histogram_grid.hpp"
#include "robust_windows.hpp"

namespace histvs {

void PhotometricServoOptions::validate() const { PhotometricOptions::validate(); }

PhotometricServoFeature::PhotometricServoFeature(const PhotometricServoOptions& options,
                                                 const CameraParameters& camera, int width, int height)
    : options_((options.validate(), options)),
      feature_(options, camera, width, height),
      depth_(options.depth,
             widenedToReach(options.depth_edges, kernels::gradientRadius(options.gradient))) {}

void PhotometricServoFeature::setDesired(const Frame& desired) {
  feature_.setDesired(desired.image);
  depth_.setDesired(desired);
}

NormalEquations PhotometricServoFeature::evaluate(const Frame& frame) {
  // The interaction at the desired image takes that image's own depth in
  // both map modes.
  const PreparedDepthView depth = options_.interaction_at_desired ? depth_.desired() : depth_.select(frame);
  if (options_.robust) return robustEquations(frame, depth);
  if (depth.empty()) return feature_.normalEquations(frame.image, frame.constant_z);
  return feature_.normalEquations(frame.image, depth);
}

NormalEquations PhotometricServoFeature::robustEquations(const Frame& frame, const PreparedDepthView& depth) {
  if (options_.implementation == Implementation::simd) {
    if (depth.empty()) return feature_.robustNormalEquations(frame.image, frame.constant_z, &carry_);
    return feature_.robustNormalEquations(frame.image, depth, &carry_);
  }
  // The scalar reference: docs/derivation.md [robust-pixels] as written, in
  // double, with L materialised and the median and MAD by nth_element.
  if (depth.empty())
    feature_.interaction(frame.image, frame.constant_z, L_, e_);
  else
    feature_.interaction(frame.image, depth, L_, e_);
  const auto n = static_cast<std::size_t>(e_.size());
  NormalEquations ne;
  ne.count = static_cast<long>(n);
  if (n == 0) return ne;
  const detail::MedianAndMad m = detail::medianAndMad(e_, n, scratch_);
  const double med = m.median;
  constexpr double kTukey = 4.685;
  const double cut = kTukey * std::max(1.4826 * m.mad, 1.0);
  for (Eigen::Index i = 0; i < e_.size(); ++i) {
    const double r = (e_[i] - med) / cut;
    const double w = std::abs(r) < 1 ? (1 - r * r) * (1 - r * r) : 0.0;
    ne.H.noalias() += w * L_.row(i).transpose() * L_.row(i);
    ne.g.noalias() += w * e_[i] * L_.row(i).transpose();
    ne.sum_squared_error += e_[i] * e_[i];
  }
  ne.feature_error = ne.sum_squared_error / static_cast<double>(n);
  return ne;
}

}  // namespace histvs
