#include "histvs/servo_loop.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "histvs/error.hpp"

namespace histvs {

void LoopOptions::validate() const {
  if (!(std::isfinite(dt) && dt > 0)) detail::fail("Sampling time dt must be finite and positive, got ", dt, ".");
  if (!(std::isfinite(success.translation_m) && success.translation_m > 0 && std::isfinite(success.rotation_deg) &&
        success.rotation_deg > 0))
    detail::fail("Success thresholds must be finite and positive, got ", success.translation_m, " m and ",
                 success.rotation_deg, " deg.");
}

std::string ServoSummary::briefReport() const {
  char buf[512];
  if (pose_known)
    std::snprintf(buf, sizeof buf, "%s after %d iterations (%s): %.4f mm, %.4f deg; %.3f ms per frame",
                  success ? "converged" : "NOT converged", iterations, toString(termination).c_str(),
                  final_error.translation_m * 1e3, final_error.rotation_deg, mean_step_ms);
  else
    std::snprintf(buf, sizeof buf, "stopped after %d iterations (%s); %.3f ms per frame", iterations,
                  toString(termination).c_str(), mean_step_ms);
  return buf;
}

ServoSummary runServo(Plant& plant, Servo& servo, const LoopOptions& options, const ProgressCallback& progress) {
  options.validate();
  if (!servo.hasDesired()) detail::fail("runServo needs a servo with its desired frame set (Servo::setDesired).");
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  ServoSummary summary;
  if (auto e = plant.poseError()) {
    summary.pose_known = true;
    summary.initial_error = *e;
  }
  summary.records.reserve(static_cast<std::size_t>(servo.stopRules().max_iterations));
  double step_ms_total = 0;
  for (;;) {
    const Frame frame = plant.observe();
    const auto t0 = Clock::now();
    const ServoStep step = servo.step(frame);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    step_ms_total += ms;

    IterationRecord rec;
    rec.iteration = step.iteration;
    rec.time_s = step.iteration * options.dt;
    rec.velocity = step.velocity;
    rec.feature_error = step.feature_error;
    rec.step_ms = ms;
    rec.stage = step.stage;
    rec.status = step.status;
    if (auto e = plant.poseError()) {
      rec.translation_error_m = e->translation_m;
      rec.rotation_error_deg = e->rotation_deg;
    }
    summary.records.push_back(rec);
    if (progress) progress(rec);
    if (step.finished()) {
      summary.termination = step.status;
      summary.message = step.message;
      break;
    }
    plant.actuate(step.velocity, options.dt);
  }
  summary.iterations = static_cast<int>(summary.records.size());
  summary.mean_step_ms = summary.iterations ? step_ms_total / summary.iterations : 0.0;
  summary.switch_iterations = servo.switchIterations();
  if (auto e = plant.poseError()) {
    summary.final_error = *e;
    summary.success =
        e->translation_m < options.success.translation_m && e->rotation_deg < options.success.rotation_deg;
  } else {
    summary.success = summary.termination == ServoStatus::converged || summary.termination == ServoStatus::stalled;
  }
  summary.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return summary;
}

}  // namespace histvs
