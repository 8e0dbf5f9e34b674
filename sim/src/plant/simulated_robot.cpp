#include "histvs_sim/plant/simulated_robot.hpp"

#include <cmath>

#include "histvs/error.hpp"

namespace histvs::sim {

bool RobotOptions::ideal() const {
  return delay_frames == 0 && !limits.any() && actuation_noise == 0 && period_jitter == 0;
}

void RobotOptions::validate() const {
  if (!(std::isfinite(delay_frames) && delay_frames >= 0 && delay_frames <= 16))
    detail::fail("The robot's delay must be in [0, 16] frames, got ", delay_frames, ".");
  limits.validate();
  if (!(std::isfinite(actuation_noise) && actuation_noise >= 0 && actuation_noise <= 1))
    detail::fail("The actuation noise must be in [0, 1] (a relative error), got ", actuation_noise, ".");
  if (!(std::isfinite(period_jitter) && period_jitter >= 0 && period_jitter < 1))
    detail::fail("The period jitter must be in [0, 1) (a fraction of the period), got ", period_jitter, ".");
}

namespace {

// Uniform double in [0, 1) from 53 random bits, the same on every platform.
double uniform(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

// Standard normal by Box-Muller from uniform(): platform-independent, unlike
// std::normal_distribution.
double normal(std::mt19937_64& g) {
  const double u = 1.0 - uniform(g), w = uniform(g);
  return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * M_PI * w);
}

}  // namespace

SimulatedRobot::SimulatedRobot(const RobotOptions& options) : options_(options), rng_(options.seed) {
  options_.validate();
}

Pose SimulatedRobot::advance(const Vector6d& command, double dt) {
  if (!command.allFinite()) detail::fail("The velocity sent to the robot is not finite.");
  if (!(std::isfinite(dt) && dt > 0)) detail::fail("The robot's period must be finite and positive, got ", dt, " s.");
  if (options_.ideal()) return expSE3(command * dt);

  const double period = options_.period_jitter > 0 ? dt * (1 + options_.period_jitter * (2 * uniform(rng_) - 1)) : dt;
  queue_.push_back({now_ + options_.delay_frames * dt, command});
  // A start within this of a period's end belongs to the next period, so
  // that whole-frame delays do not leave slivers of rounding.
  const double eps = 1e-9 * dt;
  const double end = now_ + period;
  Pose motion = Pose::Identity();
  double t = now_;
  while (t < end) {
    if (!queue_.empty() && queue_.front().start <= t + eps) {
      tracked_ = limitVelocity(queue_.front().velocity, tracked_, dt, options_.limits);
      applied_ = tracked_;
      if (options_.actuation_noise > 0)
        for (int i = 0; i < 6; ++i) applied_(i) *= 1 + options_.actuation_noise * normal(rng_);
      queue_.pop_front();
      continue;
    }
    const double next = queue_.empty() || queue_.front().start >= end - eps ? end : queue_.front().start;
    motion = motion * expSE3(applied_ * (next - t));
    t = next;
  }
  now_ = end;
  return motion;
}

}  // namespace histvs::sim
