#include "histvs/servo_loop.hpp"

#include <chrono>
#include <cmath>
#include <algorithm>
#include <cstdio>

#include "histvs/error.hpp"

namespace histvs {

void ServoOptions::validate() const {
  if (max_iterations < 1) detail::fail("max_iterations must be at least 1, got ", max_iterations, ".");
  if (!(std::isfinite(dt) && dt > 0)) detail::fail("Sampling time dt must be finite and positive, got ", dt, ".");
  if (!(std::isfinite(stop_feature_error) && stop_feature_error >= 0))
    detail::fail("stop_feature_error must be finite and non-negative, got ", stop_feature_error, ".");
  if (!(std::isfinite(stop_velocity) && stop_velocity >= 0))
    detail::fail("stop_velocity must be finite and non-negative, got ", stop_velocity, ".");
  if (stop_patience < 1) detail::fail("stop_patience must be at least 1, got ", stop_patience, ".");
  if (stall_iterations < 0) detail::fail("stall_iterations must be non-negative, got ", stall_iterations, ".");
  if (!(std::isfinite(stall_ratio) && stall_ratio >= 0 && stall_ratio < 1))
    detail::fail("stall_ratio must be in [0, 1), got ", stall_ratio, ".");
  control.validate();
}

std::string ServoSummary::briefReport() const {
  char buf[256];
  if (pose_known)
    std::snprintf(buf, sizeof buf, "%s after %d iterations (%s): %.4f mm, %.4f deg; %.3f ms per frame",
                  converged ? "converged" : "NOT converged", iterations, stop_reason.c_str(),
                  final_error.translation_m * 1e3, final_error.rotation_deg, mean_feature_ms);
  else
    std::snprintf(buf, sizeof buf, "stopped after %d iterations (%s); %.3f ms per frame", iterations,
                  stop_reason.c_str(), mean_feature_ms);
  return buf;
}

namespace {

// The stall rule of ServoOptions, over the records of the current phase.
bool stalled(const std::vector<IterationRecord>& records, const ServoOptions& o, int phase) {
  const int w = o.stall_iterations;
  if (w == 0) return false;
  const int n = static_cast<int>(records.size());
  int first = n;
  while (first > 0 && records[first - 1].phase == phase) --first;
  if (n - first < 2 * w) return false;
  double before = records[first].feature_error, recent = records[n - w].feature_error;
  for (int i = first; i < n - w; ++i) before = std::min(before, records[i].feature_error);
  for (int i = n - w; i < n; ++i) recent = std::min(recent, records[i].feature_error);
  return recent > (1.0 - o.stall_ratio) * before;
}

}  // namespace

ServoSummary runServo(Plant& plant, ServoFeature& feature, const ServoOptions& options,
                      const ProgressCallback& progress) {
  options.validate();
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  ServoSummary summary;
  if (auto e = plant.poseError()) {
    summary.pose_known = true;
    summary.initial_error = *e;
  }
  summary.stop_reason = "iteration limit";
  int slow = 0;
  double feature_ms_total = 0;
  ControlOptions control = options.control;  // carries the adapted mu
  double previous_error = 0;
  int previous_phase = -1;
  for (int it = 0; it < options.max_iterations; ++it) {
    const Frame frame = plant.observe();
    const auto t0 = Clock::now();
    const NormalEquations ne = feature.evaluate(frame, it);
    if (control.adaptive_mu) {
      // A new phase brings a new error scale: start its damping afresh.
      if (feature.phase() != previous_phase)
        control.mu = options.control.mu;
      else
        control.mu = ne.feature_error < previous_error ? std::max(control.mu_min, control.mu * control.mu_decrease)
                                                       : std::min(control.mu_max, control.mu * control.mu_increase);
      previous_error = ne.feature_error;
      previous_phase = feature.phase();
    }
    const Vector6d v = velocity(ne.H, ne.g, control, it);
    const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    feature_ms_total += ms;

    IterationRecord rec;
    rec.iteration = it;
    rec.time_s = it * options.dt;
    rec.velocity = v;
    rec.feature_error = ne.feature_error;
    rec.feature_ms = ms;
    rec.phase = feature.phase();
    if (auto e = plant.poseError()) {
      rec.translation_error_m = e->translation_m;
      rec.rotation_error_deg = e->rotation_deg;
    }
    summary.records.push_back(rec);
    if (progress) progress(rec);
    feature.observeVelocity(v);

    if (!v.allFinite()) {
      summary.stop_reason = "non-finite velocity";
      break;
    }
    if (options.stop_feature_error > 0 && ne.feature_error <= options.stop_feature_error) {
      summary.stop_reason = "feature error below tolerance";
      break;
    }
    slow = v.norm() < options.stop_velocity ? slow + 1 : 0;
    const char* stop = nullptr;
    if (options.stop_velocity > 0 && slow >= options.stop_patience)
      stop = "velocity below tolerance";
    else if (feature.phase() == rec.phase && stalled(summary.records, options, rec.phase))
      stop = "feature error stalled";
    // A staged feature takes a stopping rule as its cue to switch stages.
    if (stop && !feature.advance()) {
      summary.stop_reason = stop;
      break;
    }
    if (stop) slow = 0;
    plant.actuate(v, options.dt);
  }
  summary.iterations = static_cast<int>(summary.records.size());
  summary.mean_feature_ms = summary.iterations ? feature_ms_total / summary.iterations : 0.0;
  if (auto e = plant.poseError()) {
    summary.final_error = *e;
    summary.converged =
        e->translation_m < options.success.translation_m && e->rotation_deg < options.success.rotation_deg;
  } else {
    summary.converged = summary.stop_reason != "iteration limit" && summary.stop_reason != "non-finite velocity";
  }
  summary.wall_time_s = std::chrono::duration<double>(Clock::now() - start).count();
  return summary;
}

}  // namespace histvs
