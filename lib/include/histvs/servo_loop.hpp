#pragma once
// The closed loop around a Servo: observe, step, actuate, until the servo
// stops; a record per iteration and a summary (Ceres-style: options in,
// summary out). It holds only the plant's I/O and the recording: every
// decision is the Servo's, so a loop of your own that calls Servo::step
// gets exactly this trajectory.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "histvs/servo.hpp"

namespace histvs {

// What the loop drives: a camera on a robot, or a simulator.
class Plant {
 public:
  virtual ~Plant() = default;
  // The current frame; its views stay valid until the next actuate().
  virtual Frame observe() = 0;
  // Apply the camera-frame velocity for dt seconds.
  virtual void actuate(const Vector6d& v, double dt) = 0;
  // The true pose error c*Mc when the plant knows it (a simulator does); it
  // is recorded and judges success, and never steers the loop.
  virtual std::optional<PoseError> poseError() const { return std::nullopt; }
};

struct LoopOptions {
  double dt = 0.04;  // the paper's 25 Hz
  // Success, judged on the true pose error when the plant knows it.
  PoseError success{1e-3, 0.1};
  void validate() const;
};

struct IterationRecord {
  int iteration = 0;
  double time_s = 0;
  Vector6d velocity = Vector6d::Zero();  // as sent: zero at the final step
  double feature_error = 0;
  double translation_error_m = -1;  // -1 when the plant does not know it
  double rotation_error_deg = -1;
  double step_ms = 0;  // Servo::step: feature, interaction, law, rules
  int stage = 0;
  ServoStatus status = ServoStatus::running;
};

struct ServoSummary {
  // Judged on the true pose error (below LoopOptions::success) when the
  // plant knows it; otherwise whether the servo ended converged or stalled.
  bool success = false;
  bool pose_known = false;
  int iterations = 0;
  // The final status and its sentence.
  ServoStatus termination = ServoStatus::running;
  std::string message;
  std::vector<int> switch_iterations;  // Servo::switchIterations()
  PoseError initial_error, final_error;
  double mean_step_ms = 0;
  double wall_time_s = 0;
  std::vector<IterationRecord> records;

  // One line: success or not, iterations, final errors, time per frame.
  std::string briefReport() const;
};

using ProgressCallback = std::function<void(const IterationRecord&)>;

// Runs the servo from its current state (the caller has called setDesired)
// until it stops. Throws InvalidArgument on bad options; exceptions from
// the plant or the features propagate.
ServoSummary runServo(Plant& plant, Servo& servo, const LoopOptions& options = {},
                      const ProgressCallback& progress = {});

}  // namespace histvs
