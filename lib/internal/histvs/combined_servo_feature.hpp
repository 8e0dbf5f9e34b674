#pragma once
// Several features in one stage (docs/derivation.md [combined-stage]): their
// residuals stacked, so that the velocity law solves one least-squares
// problem over all of them. Features have errors in different units and
// of different sizes (a few hundred bin residuals against tens of
// thousands of pixels), so each one's normal equations are scaled by a
// weight before they are summed:
//
//   none:           w_f = 1, the plain stack
//   residual-count: w_f = 1 / n_f, each feature's mean squared residual
//   desired-trace:  w_f = 1 / trace(H_f) at the desired frame, so that
//                   every feature brings the same curvature at the goal
//                   (the default; fixed once the goal is set)
#include <memory>
#include <vector>

#include "histvs/servo_feature.hpp"
#include "histvs/stage_options.hpp"

namespace histvs {

class CombinedServoFeature : public ServoFeature {
 public:
  CombinedServoFeature(std::vector<std::unique_ptr<ServoFeature>> features, FeatureWeighting weighting);

  void setDesired(const Frame& desired) override;
  // sum_f w_f (H_f, g_f, |e_f|^2, feature error f); count is every row.
  NormalEquations evaluate(const Frame& current) override;
  // "histogram+orientation", from the features' names.
  std::string name() const override;
  // The weights of the last evaluation, one per feature.
  const std::vector<double>& weights() const { return weights_; }
  ServoFeature& feature(int i);

 private:
  std::vector<std::unique_ptr<ServoFeature>> features_;
  FeatureWeighting weighting_;
  std::vector<double> weights_;
  bool has_desired_ = false;
};

}  // namespace histvs
