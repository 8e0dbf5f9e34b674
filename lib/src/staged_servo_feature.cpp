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

namespace {

std::vector<std::unique_ptr<ServoFeature>> pair(std::unique_ptr<ServoFeature> a, std::unique_ptr<ServoFeature> b) {
  std::vector<std::unique_ptr<ServoFeature>> v;
  v.push_back(std::move(a));
  v.push_back(std::move(b));
  return v;
}

}  // namespace

StagedServoFeature::StagedServoFeature(std::vector<std::unique_ptr<ServoFeature>> stages, SwitchRule rule)
    : stages_(std::move(stages)), rule_(rule) {
  if (stages_.size() < 2) detail::fail("A staged feature needs at least two stages, got ", stages_.size(), ".");
  for (const auto& s : stages_)
    if (!s) detail::fail("A staged feature's stages must not be null.");
  rule_.validate();
  switch_iterations_.assign(stages_.size() - 1, -1);
}

StagedServoFeature::StagedServoFeature(std::unique_ptr<ServoFeature> first, std::unique_ptr<ServoFeature> second,
                                       SwitchRule rule)
    : StagedServoFeature(pair(std::move(first), std::move(second)), rule) {}

void StagedServoFeature::setDesired(const Frame& desired) {
  for (auto& s : stages_) s->setDesired(desired);
  z_ = desired.constant_z;
  phase_ = 0;
  slow_ = 0;
  switch_iterations_.assign(stages_.size() - 1, -1);
}

NormalEquations StagedServoFeature::evaluate(const Frame& current, int iteration) {
  iteration_ = iteration;
  return stages_[static_cast<std::size_t>(phase_)]->evaluate(current, iteration);
}

void StagedServoFeature::observeVelocity(const Vector6d& v) {
  if (phase_ + 1 >= static_cast<int>(stages_.size())) return;
  const bool slow = v.head<3>().norm() / z_ < rule_.translation && v.tail<3>().norm() < rule_.rotation;
  slow_ = slow ? slow_ + 1 : 0;
  if (slow_ >= rule_.patience) advance();
}

bool StagedServoFeature::advance() {
  if (phase_ + 1 >= static_cast<int>(stages_.size())) return false;
  switch_iterations_[static_cast<std::size_t>(phase_)] = iteration_ + 1;
  ++phase_;
  slow_ = 0;
  return true;
}

std::string StagedServoFeature::name() const {
  std::string n;
  for (const auto& s : stages_) {
    if (!n.empty()) n += '+';
    n += s->name();
  }
  return n;
}

nlohmann::json StagedServoFeature::describe() const {
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& s : stages_) stages.push_back(s->describe());
  return {{"type", "staged"},
          {"stages", stages},
          {"switch",
           {{"translation_over_z", rule_.translation},
            {"rotation", rule_.rotation},
            {"patience", rule_.patience},
            {"or", "the stage's feature error stalled"}}},
          // The first switch (-1: none), and every one.
          {"switch_iteration", switch_iterations_.front()},
          {"switch_iterations", switch_iterations_}};
}

}  // namespace histvs
