#pragma once
// The closed loop: observe, evaluate the feature, compute the velocity,
// actuate; with stopping rules on image information only, a record per
// iteration, and a summary (Ceres-style: options in, summary out).
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "histvs/control_law.hpp"
#include "histvs/servo_feature.hpp"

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

struct ServoOptions {
  int max_iterations = 1500;
  double dt = 0.04;  // the paper's 25 Hz
  ControlOptions control;
  // Stop when the feature error falls to this value (0: never).
  double stop_feature_error = 0;
  // Stop when |v| (m/s and rad/s in one norm) stays below this for
  // stop_patience consecutive iterations (0: never).
  double stop_velocity = 1e-5;
  int stop_patience = 3;
  // Stop when the feature error has stalled: its best value over the last
  // stall_iterations iterations improves on the best before them by less
  // than the fraction stall_ratio (0 iterations: never). With 8-bit images
  // the error and the velocity settle on a noise floor instead of zero, so
  // this is the rule that ends converged runs.
  int stall_iterations = 60;
  double stall_ratio = 0.01;
  // Success, judged on the true pose error when the plant knows it.
  PoseError success{1e-3, 0.1};

  void validate() const;
};

struct IterationRecord {
  int iteration = 0;
  double time_s = 0;
  Vector6d velocity = Vector6d::Zero();
  double feature_error = 0;
  double translation_error_m = -1;  // -1 when the plant does not know it
  double rotation_error_deg = -1;
  double feature_ms = 0;  // feature + interaction + control law
  int phase = 0;
};

struct ServoSummary {
  bool converged = false;
  bool pose_known = false;
  int iterations = 0;
  std::string stop_reason;
  PoseError initial_error, final_error;
  double mean_feature_ms = 0;
  double wall_time_s = 0;
  std::vector<IterationRecord> records;

  // One line: converged or not, iterations, final errors, time per frame.
  std::string briefReport() const;
};

using ProgressCallback = std::function<void(const IterationRecord&)>;

// The caller has set the feature's desired frame. Throws InvalidArgument on
// bad options; exceptions from the plant or the feature propagate.
ServoSummary runServo(Plant& plant, ServoFeature& feature, const ServoOptions& options,
                      const ProgressCallback& progress = {});

}  // namespace histvs
