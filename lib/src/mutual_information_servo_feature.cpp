#include "histvs/mutual_information_servo_feature.hpp"

#include "histvs_kernels/gradient.hpp"

namespace histvs {

MutualInformationServoFeature::MutualInformationServoFeature(const MutualInformationServoOptions& options,
                                                             const CameraParameters& camera, int width, int height)
    : options_((options.validate(), options)),
      mi_(options, camera, width, height),
      depth_(options.depth, widenedToReach(options.depth_edges, kernels::gradientRadius(options.gradient))) {}

void MutualInformationServoFeature::setDesired(const Frame& desired) {
  depth_.setDesired(desired);
  mi_.setDesired(desired.image, depth_.desired(), desired.constant_z);
}

// docs/derivation.md [mi-newton]: maximising MI is minimising -MI, whose
// gradient and Hessian are -G and -H.
NormalEquations MutualInformationServoFeature::evaluate(const Frame& current) {
  const MiDerivatives& d = mi_.evaluate(current.image, depth_.select(current), current.constant_z);
  NormalEquations ne;
  ne.H = -d.hessian;
  ne.g = -d.gradient;
  ne.feature_error = mi_.desiredMi() - d.mi;
  ne.sum_squared_error = ne.feature_error;
  ne.count = 1;
  return ne;
}

}  // namespace histvs
