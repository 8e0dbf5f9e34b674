#pragma once
// The servo: the whole of a visual-servoing method behind two calls, for
// any loop (histvs's simulator, ViSP's, a robot's). It owns the feature
// stages, the velocity law and its state (mu schedule, adaptive damping),
// the rule that switches stages, and the rules that end the servo. Each
// step takes the current frame and returns the camera velocity to send,
// with a status that says, in a sentence, what happened:
//
//   histvs::Servo servo(histvs::method(histvs::kDefaultMethod), camera, 320, 240);
//   servo.setDesired(desired_frame);
//   for (;;) {
//     const histvs::ServoStep s = servo.step(grab());
//     robot.setVelocity(s.velocity);          // zero once the servo has stopped
//     if (s.finished()) break;                 // s.status, s.message say why
//   }
//
// Every rule uses image information only (the velocities and feature errors
// it computed), never the true pose (docs/derivation.md [switch-rule],
// [stop-rules], [scene-lost]).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "histvs/control_law.hpp"
#include "histvs/method.hpp"
#include "histvs/names.hpp"
#include "histvs/robot_model.hpp"
#include "histvs/servo_feature.hpp"
#include "histvs/texture_coverage.hpp"

namespace histvs {

namespace detail {
class RollDisc;
}

enum class ServoStatus : int {
  running,          // the step ran; send its velocity
  stage_switched,   // the step ran and the next frame goes to the next stage
  gain_lowered,     // the step ran; the velocity oscillated, so the gain is halved from the next step on
  converged,        // final: the velocity (or the feature error) fell below its tolerance
  stalled,          // final: the last stage's error stopped improving (how 8-bit runs end at the goal)
  scene_lost,       // final: the view has left the scene, the error keeps growing, or the view leaves the feature undefined
  iteration_limit,  // final: max_iterations steps taken
  failed,           // final: the normal equations or the velocity are not finite
  oscillating,      // final: the error stopped improving while the velocity oscillated (docs/derivation.md [oscillation-rule])
  workspace_limit,  // final: held on the sphere of StopRules::workspace_radius, the run made no progress (docs/derivation.md [workspace-hold])
  rolling,          // the step ran: the camera turns about its optical axis by what the roll search found, then the
                    // servo starts again from stage 1 (RollSearchRule)
};

// Whether a status ends the servo.
bool isFinal(ServoStatus status);

// When the velocity oscillates (docs/derivation.md [oscillation-rule]): a
// loop with more delay than its gain allows (docs/derivation.md
// [delay-stability]) sends velocities that keep reversing, with a period of
// about 2 (2d + 1) frames for d periods of delay. Over the last `window`
// steps, with x = (v / Z, w) and rho(L) = sum x_k . x_{k-L} / sum |x_k|^2,
// the velocity oscillates when some lag L <= window / 2 has
// rho(L) < correlation and the motion per period, rms |x| times the
// robot's period, exceeds `amplitude` (a fraction of Z, or radians): a
// noise floor reverses too, but by far less. The servo then halves its gain,
// at most max_reductions times; after that, a stall is reported as
// oscillating.
struct OscillationRule {
  int window = 36;  // 0: never
  double correlation = -0.6;
  double amplitude = 1e-4;
  int max_reductions = 3;
  void validate() const;
};

// What a stall of the last stage tries before it is reported
// (docs/derivation.md [roll-search]): a 5 x 5 grid of windows is not
// invariant to a roll about the optical axis, and a start rolled by more
// than about 45 deg settles in a false minimum. The current view, turned
// about the principal point by each multiple of step_deg (what a camera
// rolled about its optical axis sees, whatever the scene), is compared with
// the desired one by the first stage's feature, both kept to the disc
// inscribed in the image. When a turn's feature error is below `ratio`
// times the unturned view's, the servo rolls the camera by it (within the
// robot's limits, then waits out the delay it is told of) and starts again
// from stage 1, at most `tries` times; otherwise the stall is reported.
// It turns only when the view is not aligned: the views turned by one step
// either way within `sharpness` times the unturned view's error (at the
// goal a step's turn multiplies it by 8 or more). When no turn matches
// better, the view is not aligned and no stage after the first brought its
// error below half_turn_progress of its first, the camera turns by 180
// deg, which maps the grid of windows onto itself (not after a half turn
// of this kind: it would come back; docs/derivation.md [half-turn]). A run
// that ends at the goal ends as before, after one search (360 / step_deg
// evaluations of the first stage, each on a fresh copy of it, so that a
// light tracker's state does not follow the turns).
struct RollSearchRule {
  int tries = 3;  // 0: never
  double step_deg = 15;
  double ratio = 0.95;
  double sharpness = 2;           // 0: no such test (and no half turn)
  double half_turn_progress = 0.8;  // 0: no half turn
  // Throws InvalidArgument naming the first bad field.
  void validate() const;
};

// When the servo stops (docs/derivation.md [stop-rules], [scene-lost]).
struct StopRules {
  int max_iterations = 1500;
  // converged: the feature error falls to this (0: never).
  double feature_error = 0;
  // converged: |v| (m/s and rad/s in one norm) stays below this for
  // velocity_patience consecutive iterations (0: never).
  double velocity = 1e-5;
  int velocity_patience = 3;
  // stalled: the feature error's best value over the last stall_iterations
  // iterations of the stage improves on its best before them by less than
  // the fraction stall_ratio (0 iterations: never). With 8-bit images the
  // error and the velocity settle on a noise floor instead of zero, so this
  // is the rule that ends converged runs. Before the last stage it switches
  // stages instead.
  int stall_iterations = 60;
  double stall_ratio = 0.01;
  // scene lost, by texture: the fraction of the current image without
  // texture (texture_coverage.hpp) exceeds by more than this (0: never) the
  // desired image's or, when every view of the run so far had less texture
  // than the desired one, the best of them: a start past the scene's edge
  // is not a scene lost, leaving the best view by this much is.
  double lost_untextured = 0.3;
  TextureCoverageOptions texture;
  // scene lost, by error: the feature error, and the law's error with its
  // robust weights, have risen at each of the last lost_rising_iterations
  // iterations (0: never) and the feature error stands above
  // lost_rising_ratio times its best in the stage.
  int lost_rising_iterations = 25;
  double lost_rising_ratio = 2.0;
  OscillationRule oscillation;
  // workspace: the ball, of this radius about where the run started
  // (metres; 0: none), that the servo keeps the camera centre in by its own
  // account of the velocities it has sent: a velocity that would leave it
  // is held on its sphere, the outward part cut, the rest sent. A stage
  // held for stall_iterations iterations in a row hands over to the next;
  // the last one ends the run as workspace-limit then, or when it stalls or
  // settles held there. For a robot program that knows how far from
  // the goal it starts: a run that fails slides away while its error falls
  // (docs/real-robot.md), and no rule on the error alone tells it from one
  // that converges.
  double workspace_radius = 0;
  // What a stall of the last stage tries first (servos built from a Method).
  RollSearchRule roll_search;

  // Throws InvalidArgument naming the first bad field.
  void validate() const;
};

struct ServoStep {
  // The camera velocity (v, w) in the camera frame to send to the robot;
  // zero once the servo has stopped. Within the robot's limits when the
  // servo knows them (RobotModel::limits).
  Vector6d velocity = Vector6d::Zero();
  // What the velocity law asked for, before the limits.
  Vector6d requested = Vector6d::Zero();
  ServoStatus status = ServoStatus::running;
  // A sentence on what happened, for every status but running (empty then).
  std::string message;
  double feature_error = 0;
  int stage = 0;      // the stage that evaluated this frame (0-based)
  int iteration = 0;  // steps before this one since setDesired
  double mu = 0;      // the LM damping this step used
  double gain_scale = 1;  // the factor on the law's gain this step used (OscillationRule)
  bool finished() const { return isFinal(status); }
};

class Servo {
 public:
  // The stages, law and switch rule of a method, at an image size and camera.
  // `robot` is what the servo knows of the robot that applies its velocities:
  // told a delay, it compensates it; told limits, it keeps its output within
  // them (robot_model.hpp).
  Servo(const Method& method, const CameraParameters& camera, int width, int height, const StopRules& stop = {},
        const RobotModel& robot = {});
  // Stages of your own (at least one, none null), in the order they run.
  Servo(std::vector<std::unique_ptr<ServoFeature>> stages, const ControlOptions& control, const SwitchRule& rule,
        const StopRules& stop = {}, const std::string& name = "custom", const RobotModel& robot = {});
  ~Servo();
  Servo(Servo&&) noexcept;
  Servo& operator=(Servo&&) noexcept;

  // Sets the goal and (re)starts the servo: stage 0, iteration 0, the law's
  // state cleared. The caller's buffers may change afterwards.
  void setDesired(const Frame& desired);
  // One iteration. Throws InvalidArgument before setDesired, after a final
  // status (call setDesired to servo again), or on a bad frame.
  ServoStep step(const Frame& current);

  bool hasDesired() const { return has_desired_; }
  bool finished() const { return isFinal(status_); }
  // The last step's status and sentence (running before the first step).
  ServoStatus status() const { return status_; }
  const std::string& message() const { return message_; }
  int iteration() const { return iteration_; }
  int stage() const { return stage_; }
  int stageCount() const { return static_cast<int>(stages_.size()); }
  std::string stageName(int stage) const;
  ServoFeature& feature(int stage);
  // Iteration at which stage k + 1 began (-1 until it has), k = 0 .. stageCount() - 2.
  const std::vector<int>& switchIterations() const { return switch_iterations_; }
  const std::string& name() const { return name_; }
  // The method the servo was built from (none for stages of your own).
  const std::optional<Method>& method() const { return method_; }
  // The velocity law of a stage (its own, Stage::control, or the method's);
  // by default the current stage's.
  const ControlOptions& control(int stage = -1) const;
  const SwitchRule& switchRule() const { return rule_; }
  const StopRules& stopRules() const { return stop_; }
  const RobotModel& robot() const { return robot_; }

 private:
  void finish(ServoStep& out, ServoStatus status, std::string message);
  void advance(int iteration, ServoStep& out, const char* why);
  // laws: one for every stage, or one per stage.
  Servo(std::vector<std::unique_ptr<ServoFeature>> stages, const std::vector<ControlOptions>& laws,
        const SwitchRule& rule, const StopRules& stop, const std::string& name, const RobotModel& robot);
  void resetStageHistory();
  // The current stage's last error over its first (1 before it has one).
  double stageProgress() const;
  bool stalled() const;
  Vector6d pendingMotion() const;
  // The oscillation rule's test on the last window's velocities: the lag of
  // the most negative correlation, or 0 when they do not oscillate.
  int oscillationLag() const;
  std::string oscillationAdvice(int lag) const;
  // e over the stage's first error (1 before the stage has one).
  double ofStageFirst(double e) const;
  // Held on the workspace's sphere for the last stall_iterations steps.
  bool heldOut() const;
  // A hold on the workspace's sphere within the settle rule's window.
  bool heldLately(int iteration) const;
  static std::string workspaceAdvice();
  // docs/derivation.md [roll-search]: at a stall of the last stage, whether a
  // turn of the view matches better; if so the roll starts (out says so).
  bool startRoll(const Frame& frame, ServoStep& out);
  double discError(const Frame& frame, double roll);
  // A step of the roll, or of the wait for it to be applied.
  ServoStep rollStep();
  // Stage 1 again, with the laws' state and the stages' rules cleared
  // (setDesired, and the end of a roll).
  void restartStages();

  std::optional<Method> method_;
  std::string name_;
  std::vector<std::unique_ptr<ServoFeature>> stages_;
  std::vector<VelocityLaw> laws_;  // one per stage
  SwitchRule rule_;
  StopRules stop_;
  RobotModel robot_;
  // The velocities sent, the latest first, as many as the delay keeps
  // pending (docs/derivation.md [delay-predictor]).
  std::vector<Vector6d> sent_;
  bool has_desired_ = false;
  double z_ = 1.0;
  double desired_untextured_ = 0;
  double best_untextured_ = 0;  // the least untextured view since setDesired
  // Where the velocities sent since setDesired take the camera, in the
  // frame it started in (docs/derivation.md [workspace-hold]).
  Pose displacement_ = Pose::Identity();
  int held_run_ = 0;     // consecutive steps held on the workspace's sphere
  int last_held_ = -1;   // the last step held there (-1: none)
  // Held since the stages last started; a half turn refused for it.
  bool held_attempt_ = false, half_turn_held_ = false;
  int iteration_ = 0;
  int stage_ = 0;
  ServoStatus status_ = ServoStatus::running;
  std::string message_;
  std::vector<int> switch_iterations_;
  int slow_switch_ = 0;  // consecutive iterations under the switch thresholds
  int slow_stop_ = 0;    // consecutive iterations under the velocity tolerance
  // The stage's errors for the stall rule: the last stall_iterations in a
  // ring, the minimum of the older ones, and how many in all.
  std::vector<double> recent_;
  std::size_t recent_next_ = 0;
  double older_min_ = 0;
  long stage_count_ = 0;
  // The scene-lost rule on the error.
  double stage_best_ = 0, previous_error_ = 0, stage_first_ = 0;
  int rising_ = 0;
  // The same rule on the law's weighted error per residual.
  double previous_law_error_ = 0;
  int law_rising_ = 0;
  // The oscillation rule: the last window's x = (v / Z, w) in a ring, how
  // many since it was last cleared, and the gain's factor.
  std::vector<Vector6d> motion_;
  std::size_t motion_next_ = 0;
  int motion_count_ = 0;
  double gain_scale_ = 1;
  int reductions_ = 0;
  // The roll search (null disc_: none): the inscribed disc, the angle still
  // to turn (rad), the periods still to wait for it to be applied, and the
  // searches made.
  std::unique_ptr<detail::RollDisc> disc_;
  double roll_left_ = 0;
  int roll_wait_ = 0;
  bool rolling_ = false;
  int roll_tries_ = 0;
  bool blind_half_turn_ = false;  // the last roll was a half turn no search found
  // The least, over the stages after the first that ended since the stages
  // last started, of a stage's last error over its first ([half-turn]).
  double finish_progress_ = 1;
  std::vector<std::uint8_t> search_desired_;  // the desired view on the disc
  double last_error_ = 0;
};

}  // namespace histvs
