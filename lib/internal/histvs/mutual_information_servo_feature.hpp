#pragma once
// Mutual-information servoing in the servo loop (Dame & Marchand, T-RO
// 2011): the law is a Newton step on the MI, v = -lambda H^-1 G, or its
// LM-damped form (docs/derivation.md [mi-newton]). The feature hands the
// velocity law H_ne = -H and g_ne = -G, which turns the law's
// -lambda (H_ne + mu diag(H_ne))^-1 g_ne into exactly that step; its
// feature error is MI(I*, I*) - MI(I, I*), which falls to a noise floor at
// the goal.
#include <string>

#include "histvs/depth_mode.hpp"
#include "histvs/mutual_information.hpp"
#include "histvs/servo_feature.hpp"
#include "histvs/stage_options.hpp"

namespace histvs {

class MutualInformationServoFeature : public ServoFeature {
 public:
  MutualInformationServoFeature(const MutualInformationServoOptions& options, const CameraParameters& camera,
                                int width, int height);

  void setDesired(const Frame& desired) override;
  NormalEquations evaluate(const Frame& current) override;
  std::string name() const override { return "mutual-information"; }
  const MutualInformationServoOptions& options() const { return options_; }
  const MutualInformation& mi() const { return mi_; }

 private:
  MutualInformationServoOptions options_;
  MutualInformation mi_;
  DepthSelector depth_;
};

}  // namespace histvs
