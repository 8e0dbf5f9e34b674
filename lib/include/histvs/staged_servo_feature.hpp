#pragma once
// A coarse stage then a finishing stage: the histogram law brings the camera
// into the photometric feature's basin, the photometric law reaches its
// precision. The switch uses image information only: the commanded velocity
// (never the true pose, which a robot does not know).
#include <memory>

#include "histvs/servo_feature.hpp"

namespace histvs {

struct SwitchRule {
  // Switch once |v_translation| / Z and |v_rotation| have stayed below these
  // (1/s and rad/s) for `patience` consecutive iterations, or when a
  // stopping rule of the loop fires in the first stage (the feature error
  // stalled), whichever comes first.
  double translation = 0.002;
  double rotation = 0.002;
  int patience = 5;

  void validate() const;
};

class StagedServoFeature : public ServoFeature {
 public:
  StagedServoFeature(std::unique_ptr<ServoFeature> first, std::unique_ptr<ServoFeature> second, SwitchRule rule);

  void setDesired(const Frame& desired) override;
  NormalEquations evaluate(const Frame& current, int iteration) override;
  std::string name() const override;
  nlohmann::json describe() const override;
  int phase() const override { return phase_; }
  void observeVelocity(const Vector6d& v) override;
  bool advance() override;

  // Iteration at which the second stage began (-1 while in the first).
  int switchIteration() const { return switch_iteration_; }

 private:
  std::unique_ptr<ServoFeature> first_, second_;
  SwitchRule rule_;
  double z_ = 1.0;
  int phase_ = 0;
  int slow_ = 0;
  int iteration_ = 0;
  int switch_iteration_ = -1;
};

}  // namespace histvs
