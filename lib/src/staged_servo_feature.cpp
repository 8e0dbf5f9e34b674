#include "histvs/staged_servo_feature.hpp"

#include <cmath>

#include "histvs/error.hpp"

namespace histvs {

void SwitchRule::validate() const {
  if (!(std::isfinite(translation) && translation >= 0))
    detail::fail("Switch threshold on translation must be finite and non-negative, got ", translation, ".");
  if (!(std::isfinite(rotation) && rotation >= 0))
    detail::fail("Switch threshold on rotation must be finite and non-negative, got ", rotation, ".");
  if (patience < 1) detail::fail("Switch patience must be at least 1, got ", patience, ".");
}

StagedServoFeature::StagedServoFeature(std::unique_ptr<ServoFeature> first, std::unique_ptr<ServoFeature> second,
                                       SwitchRule rule)
    : first_(std::move(first)), second_(std::move(second)), rule_(rule) {
  if (!first_ || !second_) detail::fail("A staged feature needs two stages.");
  rule_.validate();
}

void StagedServoFeature::setDesired(const Frame& desired) {
  first_->setDesired(desired);
  second_->setDesired(desired);
  z_ = desired.constant_z;
  phase_ = 0;
  slow_ = 0;
  switch_iteration_ = -1;
}

NormalEquations StagedServoFeature::evaluate(const Frame& current, int iteration) {
  iteration_ = iteration;
  return (phase_ == 0 ? first_ : second_)->evaluate(current, iteration);
}

void StagedServoFeature::observeVelocity(const Vector6d& v) {
  if (phase_ != 0) return;
  const bool slow = v.head<3>().norm() / z_ < rule_.translation && v.tail<3>().norm() < rule_.rotation;
  slow_ = slow ? slow_ + 1 : 0;
  if (slow_ >= rule_.patience) advance();
}

bool StagedServoFeature::advance() {
  if (phase_ != 0) return false;
  phase_ = 1;
  switch_iteration_ = iteration_ + 1;
  return true;
}

std::string StagedServoFeature::name() const { return first_->name() + "+" + second_->name(); }

nlohmann::json StagedServoFeature::describe() const {
  return {{"type", "staged"},
          {"first", first_->describe()},
          {"second", second_->describe()},
          {"switch",
           {{"translation_over_z", rule_.translation},
            {"rotation", rule_.rotation},
            {"patience", rule_.patience},
            {"or", "first stage's feature error stalled"}}},
          {"switch_iteration", switch_iteration_}};
}

}  // namespace histvs
