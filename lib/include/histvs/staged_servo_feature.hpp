#pragma once
// Stages run one after the other: a coarse stage brings the camera into the
// next stage's basin, the last reaches its precision. histvs's default is
// the histogram law then the photometric law; coarse-to-fine puts a
// Gaussian-prefiltered histogram stage before them (the paper's s. IV-5).
// The switch uses image information only: the commanded velocity (never the
// true pose, which a robot does not know).
#include <memory>
#include <vector>

#include "histvs/servo_feature.hpp"

namespace histvs {

struct SwitchRule {
  // Move to the next stage once |v_translation| / Z and |v_rotation| have
  // stayed below these (1/s and rad/s) for `patience` consecutive
  // iterations, or when a stopping rule of the loop fires before the last
  // stage (the feature error stalled), whichever comes first.
  double translation = 0.002;
  double rotation = 0.002;
  int patience = 5;
  void validate() const;
};

class StagedServoFeature : public ServoFeature {
 public:
  // At least two stages, none null.
  StagedServoFeature(std::vector<std::unique_ptr<ServoFeature>> stages, SwitchRule rule);
  StagedServoFeature(std::unique_ptr<ServoFeature> first, std::unique_ptr<ServoFeature> second, SwitchRule rule);

  void setDesired(const Frame& desired) override;
  NormalEquations evaluate(const Frame& current, int iteration) override;
  std::string name() const override;
  nlohmann::json describe() const override;
  int phase() const override { return phase_; }
  void observeVelocity(const Vector6d& v) override;
  bool advance() override;
  // Iteration at which stage k + 1 began (-1 until it has).
  const std::vector<int>& switchIterations() const { return switch_iterations_; }

 private:
  std::vector<std::unique_ptr<ServoFeature>> stages_;
  SwitchRule rule_;
  double z_ = 1.0;
  int phase_ = 0;
  int slow_ = 0;
  int iteration_ = 0;
  std::vector<int> switch_iterations_;
};

}  // namespace histvs
