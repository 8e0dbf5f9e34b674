#include "histvs/servo.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "histvs/error.hpp"
#include "histvs/workspace.hpp"
#include "roll_search.hpp"

namespace histvs {

bool isFinal(ServoStatus s) {
  return s != ServoStatus::running && s != ServoStatus::stage_switched && s != ServoStatus::gain_lowered &&
         s != ServoStatus::rolling;
}

void OscillationRule::validate() const {
  if (window != 0 && (window < 8 || window > 512))
    detail::fail("The oscillation rule's window must be 0 (off) or 8..512 steps, got ", window, ".");
  if (!(std::isfinite(correlation) && correlation >= -1 && correlation < 0))
    detail::fail("The oscillation rule's correlation must be in [-1, 0), got ", correlation, ".");
  if (!(std::isfinite(amplitude) && amplitude >= 0))
    detail::fail("The oscillation rule's amplitude must be finite and non-negative, got ", amplitude, ".");
  if (max_reductions < 0 || max_reductions > 16)
    detail::fail("The oscillation rule's max_reductions must be in 0..16, got ", max_reductions, ".");
}

void RollSearchRule::validate() const {
  if (tries < 0 || tries > 16) detail::fail("The roll search's tries must be in 0..16 (0: never), got ", tries, ".");
  if (!(std::isfinite(step_deg) && step_deg >= 1 && step_deg <= 180))
    detail::fail("The roll search's step_deg must be in [1, 180] degrees, got ", step_deg, ".");
  if (!(std::isfinite(ratio) && ratio > 0 && ratio <= 1))
    detail::fail("The roll search's ratio must be in (0, 1], got ", ratio, ".");
  if (!(std::isfinite(half_turn_progress) && half_turn_progress >= 0 && half_turn_progress <= 1))
    detail::fail("The roll search's half_turn_progress must be in [0, 1] (0: no half turn), got ", half_turn_progress,
                 ".");
  if (!(std::isfinite(sharpness) && sharpness >= 0))
    detail::fail("The roll search's sharpness must be finite and non-negative (0: no such test), got ", sharpness,
                 ".");
}

void StopRules::validate() const {
  if (max_iterations < 1) detail::fail("max_iterations must be at least 1, got ", max_iterations, ".");
  if (!(std::isfinite(feature_error) && feature_error >= 0))
    detail::fail("The feature-error tolerance must be finite and non-negative, got ", feature_error, ".");
  if (!(std::isfinite(velocity) && velocity >= 0))
    detail::fail("The velocity tolerance must be finite and non-negative, got ", velocity, ".");
  if (velocity_patience < 1) detail::fail("velocity_patience must be at least 1, got ", velocity_patience, ".");
  if (stall_iterations < 0) detail::fail("stall_iterations must be non-negative, got ", stall_iterations, ".");
  if (!(std::isfinite(stall_ratio) && stall_ratio >= 0 && stall_ratio < 1))
    detail::fail("stall_ratio must be in [0, 1), got ", stall_ratio, ".");
  if (!(std::isfinite(lost_untextured) && lost_untextured >= 0 && lost_untextured <= 1))
    detail::fail("lost_untextured must be in [0, 1], got ", lost_untextured, ".");
  texture.validate();
  if (lost_rising_iterations < 0)
    detail::fail("lost_rising_iterations must be non-negative, got ", lost_rising_iterations, ".");
  if (!(std::isfinite(lost_rising_ratio) && lost_rising_ratio >= 1))
    detail::fail("lost_rising_ratio must be finite and at least 1, got ", lost_rising_ratio, ".");
  oscillation.validate();
  roll_search.validate();
  if (!(std::isfinite(workspace_radius) && workspace_radius >= 0))
    detail::fail("workspace_radius must be finite and non-negative (metres; 0: no limit), got ", workspace_radius,
                 ".");
}

namespace {

std::vector<std::unique_ptr<ServoFeature>> featuresOf(const Method& m, const CameraParameters& camera, int width,
                                                      int height) {
  m.validate();
  std::vector<std::unique_ptr<ServoFeature>> out;
  for (const Stage& s : m.stages) out.push_back(makeFeature(s, camera, width, height));
  return out;
}

std::string format(const char* fmt, double a, double b = 0, double c = 0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c);
  return buf;
}

std::vector<ControlOptions> lawsOf(const Method& m) {
  std::vector<ControlOptions> out;
  for (const Stage& s : m.stages) out.push_back(s.control.value_or(m.control));
  return out;
}

}  // namespace

Servo::Servo(const Method& method, const CameraParameters& camera, int width, int height, const StopRules& stop,
             const RobotModel& robot)
    : Servo(featuresOf(method, camera, width, height), lawsOf(method), method.switch_rule, stop, method.name, robot) {
  method_ = method;
  // A colour stage's views would have to turn with the grey one.
  if (stop_.roll_search.tries > 0 && !method.stages.front().find<ColourServoOptions>()) {
    disc_ = std::make_unique<detail::RollDisc>(camera, width, height);
  }
}

Servo::~Servo() = default;
Servo::Servo(Servo&&) noexcept = default;
Servo& Servo::operator=(Servo&&) noexcept = default;

Servo::Servo(std::vector<std::unique_ptr<ServoFeature>> stages, const ControlOptions& control,
             const SwitchRule& rule, const StopRules& stop, const std::string& name, const RobotModel& robot)
    : Servo(std::move(stages), std::vector<ControlOptions>{control}, rule, stop, name, robot) {}

Servo::Servo(std::vector<std::unique_ptr<ServoFeature>> stages, const std::vector<ControlOptions>& laws,
             const SwitchRule& rule, const StopRules& stop, const std::string& name, const RobotModel& robot)
    : name_(name), stages_(std::move(stages)), rule_(rule), stop_(stop), robot_(robot) {
  if (stages_.empty()) detail::fail("A servo needs at least one stage, got none.");
  // One law for every stage, or one each.
  for (std::size_t k = 0; k < stages_.size(); ++k) laws_.emplace_back(laws[laws.size() == 1 ? 0 : k]);
  for (const auto& s : stages_)
    if (!s) detail::fail("A servo's stages must not be null.");
  rule_.validate();
  stop_.validate();
  robot_.validate();
  // One more than the delay's whole periods: the one partly applied.
  sent_.assign(static_cast<std::size_t>(std::ceil(robot_.delay_frames)) + 1, Vector6d::Zero());
  switch_iterations_.assign(stages_.size() - 1, -1);
  recent_.assign(static_cast<std::size_t>(stop_.stall_iterations), 0.0);
  motion_.assign(static_cast<std::size_t>(stop_.oscillation.window), Vector6d::Zero());
}

std::string Servo::stageName(int stage) const {
  if (stage < 0 || stage >= stageCount())
    detail::fail("Stage ", stage, " does not exist; the servo has stages 0..", stageCount() - 1, ".");
  if (method_) return method_->stages[static_cast<std::size_t>(stage)].name();
  return stages_[static_cast<std::size_t>(stage)]->name();
}

const ControlOptions& Servo::control(int stage) const {
  if (stage < 0) stage = stage_;
  stageName(stage);  // checks the index
  return laws_[static_cast<std::size_t>(stage)].options();
}

ServoFeature& Servo::feature(int stage) {
  stageName(stage);  // checks the index
  return *stages_[static_cast<std::size_t>(stage)];
}

void Servo::setDesired(const Frame& desired) {
  if (desired.image.empty()) detail::fail("The desired frame has no image.");
  if (!(std::isfinite(desired.constant_z) && desired.constant_z > 0))
    detail::fail("The desired frame's constant depth must be finite and positive, got ", desired.constant_z, ".");
  for (auto& s : stages_) s->setDesired(desired);
  if (disc_) {
    const GreyView disc = disc_->turned(desired.image, 0);
    search_desired_.assign(disc.data, disc.data + static_cast<std::size_t>(disc.width) * disc.height);
  }
  z_ = desired.constant_z;
  desired_untextured_ = stop_.lost_untextured > 0 ? untexturedFraction(desired.image, stop_.texture) : 0.0;
  best_untextured_ = std::numeric_limits<double>::infinity();
  displacement_ = Pose::Identity();
  held_run_ = 0;
  last_held_ = -1;
  has_desired_ = true;
  iteration_ = 0;
  status_ = ServoStatus::running;
  message_.clear();
  std::fill(sent_.begin(), sent_.end(), Vector6d::Zero());
  motion_next_ = 0;
  gain_scale_ = 1;
  reductions_ = 0;
  roll_left_ = 0;
  roll_wait_ = 0;
  roll_tries_ = 0;
  blind_half_turn_ = false;
  last_error_ = 0;
  restartStages();
}

// docs/derivation.md [delay-predictor]: the motion the velocities already
// sent will still make before the next one starts to apply. With a delay of
// d periods, the one sent j steps ago applies from d - j to d - j + 1
// periods from now, so min(1, max(0, d + 1 - j)) of it is still to come.
Vector6d Servo::pendingMotion() const {
  Vector6d s = Vector6d::Zero();
  for (std::size_t j = 1; j <= sent_.size(); ++j)
    s += std::clamp(robot_.delay_frames + 1.0 - static_cast<double>(j), 0.0, 1.0) * sent_[j - 1];
  return s * robot_.period_s;
}

double Servo::stageProgress() const { return ofStageFirst(previous_error_); }

void Servo::resetStageHistory() {
  recent_next_ = 0;
  older_min_ = 0;
  stage_count_ = 0;
  stage_best_ = previous_error_ = stage_first_ = 0;
  rising_ = law_rising_ = 0;
  previous_law_error_ = 0;
}

// docs/derivation.md [stop-rules]: the best error of the last w iterations
// against the best of the stage's iterations before them.
bool Servo::stalled() const {
  const auto w = static_cast<long>(recent_.size());
  if (w == 0 || stage_count_ < 2 * w) return false;
  const double recent = *std::min_element(recent_.begin(), recent_.end());
  return recent > (1.0 - stop_.stall_ratio) * older_min_;
}

// docs/derivation.md [oscillation-rule].
int Servo::oscillationLag() const {
  const std::size_t w = motion_.size();
  if (w == 0 || motion_count_ < static_cast<int>(w)) return 0;
  const auto at = [&](std::size_t k) -> const Vector6d& { return motion_[(motion_next_ + k) % w]; };  // k-th oldest
  double den = 0;
  for (const Vector6d& x : motion_) den += x.squaredNorm();
  if (!(std::sqrt(den / static_cast<double>(w)) * robot_.period_s > stop_.oscillation.amplitude)) return 0;
  double lowest = 0;
  int lag = 0;
  for (std::size_t L = 1; L <= w / 2; ++L) {
    double num = 0;
    for (std::size_t k = L; k < w; ++k) num += at(k).dot(at(k - L));
    if (num / den < lowest) {
      lowest = num / den;
      lag = static_cast<int>(L);
    }
  }
  return lowest < stop_.oscillation.correlation ? lag : 0;
}

// Reversals every `lag` steps: a period of 2 lag frames, which a loop with d
// periods of delay at its stability bound has for lag = 2 d + 1
// (docs/derivation.md [delay-stability]).
std::string Servo::oscillationAdvice(int lag) const {
  const int delay = std::max(0, (lag - 1) / 2);
  const double g = laws_[static_cast<std::size_t>(stage_)].options().lambda * gain_scale_ * robot_.period_s;
  const double bound = 2 * std::sin(M_PI / (2 * (2 * std::max(delay, 1) + 1)));
  char buf[640];
  std::snprintf(buf, sizeof buf,
                "the velocity reversed every %d steps or so (a period of about %d frames), which points to about %d "
                "period(s) of delay the servo is not told of, or a gain too high for the delay: lambda dt is %.3g, "
                "and with %d period(s) of delay the loop needs lambda dt below %.2f divided by how far the "
                "interaction matrix is off. Tell the servo the robot's delay (RobotModel::delay_frames, "
                "--compensate-delay) or lower lambda",
                lag, 2 * lag, delay, g, std::max(delay, 1), bound);
  return buf;
}

// resetStageHistory zeroes stage_first_ with the stage's count.
double Servo::ofStageFirst(double e) const { return stage_first_ > 0 ? e / stage_first_ : 1.0; }

bool Servo::heldOut() const {
  return stop_.workspace_radius > 0 && stop_.stall_iterations > 0 && held_run_ >= stop_.stall_iterations;
}

bool Servo::heldLately(int iteration) const {
  // Over the settle rule's window: on the sphere at the end, not a run that
  // touched it and then closed on a goal just inside.
  const int window = stop_.velocity_patience + 1;
  return stop_.workspace_radius > 0 && last_held_ >= 0 && iteration - last_held_ < window;
}

std::string Servo::workspaceAdvice() {
  return " Raise StopRules::workspace_radius (--workspace-radius) if the goal is that far, or start closer.";
}

void Servo::finish(ServoStep& out, ServoStatus status, std::string message) {
  out.velocity.setZero();
  out.requested.setZero();
  out.status = status;
  out.message = std::move(message);
}

void Servo::advance(int iteration, ServoStep& out, const char* why) {
  switch_iterations_[static_cast<std::size_t>(stage_)] = iteration + 1;
  if (stage_ > 0) finish_progress_ = std::min(finish_progress_, stageProgress());
  const std::string from = stageName(stage_);
  ++stage_;
  slow_switch_ = 0;
  resetStageHistory();
  out.status = ServoStatus::stage_switched;
  out.message = "Switched from stage " + std::to_string(stage_) + " (" + from + ") to stage " +
                std::to_string(stage_ + 1) + " (" + stageName(stage_) + ") after iteration " +
                std::to_string(iteration) + ": " + why + ".";
}

ServoStep Servo::step(const Frame& frame) {
  if (!has_desired_) detail::fail("The servo has no desired frame: call setDesired first.");
  if (finished())
    detail::fail("The servo has stopped (", toString(status_), ": ", message_,
                 ") Call setDesired to servo again.");
  if (rolling_) return rollStep();
  ServoStep out;
  out.iteration = iteration_;
  out.stage = stage_;
  const int it = iteration_++;
  NormalEquations ne;
  try {
    ne = stages_[static_cast<std::size_t>(stage_)]->evaluate(frame);
  } catch (const UndefinedFeature& e) {
    finish(out, ServoStatus::scene_lost,
           "The view has left the scene: stage " + std::to_string(stage_ + 1) + " (" + stageName(stage_) +
               ") is undefined on it. " + e.what());
    status_ = out.status;
    message_ = out.message;
    return out;
  }
  out.feature_error = ne.feature_error;

  if (!ne.H.allFinite() || !ne.g.allFinite() || !std::isfinite(ne.feature_error)) {
    finish(out, ServoStatus::failed, "The normal equations of stage " + std::to_string(stage_ + 1) + " (" +
                                         stageName(stage_) + ") are not finite (NaN or infinity).");
  } else if (stop_.lost_untextured > 0) {
    // Against the desired view or the best view of the run, whichever has
    // less texture: a start that already sees past the scene's edge is
    // where the user put the camera, not a view that has left the scene
    // (derivation.md [scene-lost]).
    const double f = untexturedFraction(frame.image, stop_.texture);
    best_untextured_ = std::min(best_untextured_, f);
    if (f > std::max(desired_untextured_, best_untextured_) + stop_.lost_untextured)
      finish(out, ServoStatus::scene_lost,
             format("The view has left the scene: %.0f%% of the image has no texture, against %.0f%% in the "
                    "desired view and %.0f%% at best in this run.",
                    100 * f, 100 * desired_untextured_, 100 * best_untextured_));
  }
  if (out.finished()) {
    status_ = out.status;
    message_ = out.message;
    return out;
  }

  // Told a delay, the law works on the error the camera will have when this
  // velocity starts to apply: g + H s, s the motion still pending.
  NormalEquations predicted = ne;
  if (robot_.delay_frames > 0) predicted.g += ne.H * pendingMotion();
  VelocityLaw& law = laws_[static_cast<std::size_t>(stage_)];
  Vector6d requested = gain_scale_ * law.step(predicted, it, stage_);
  // docs/derivation.md [step-bound].
  if (const double b = law.options().max_step; b > 0 && requested.allFinite()) {
    const double t = requested.head<3>().norm() * robot_.period_s / (b * z_);
    const double r = requested.tail<3>().norm() * robot_.period_s / b;
    if (std::max(t, r) > 1) requested /= std::max(t, r);
  }
  out.mu = law.mu();
  out.gain_scale = gain_scale_;
  out.requested = requested;
  // Within the workspace ball (docs/derivation.md [workspace-hold]), then
  // what the robot will apply: within its limits, keeping the direction.
  const Vector6d inside = stop_.workspace_radius > 0 && requested.allFinite()
                              ? holdInBall(displacement_, requested, robot_.period_s, stop_.workspace_radius)
                              : requested;
  const bool held = inside != requested;
  held_run_ = held ? held_run_ + 1 : 0;
  if (held) {
    last_held_ = it;
    held_attempt_ = true;
  }
  const Vector6d v = robot_.limits.any() ? limitVelocity(inside, sent_.front(), robot_.period_s, robot_.limits)
                                         : inside;
  out.velocity = v;
  // Where this velocity takes the camera, for the hold's next step.
  const Pose next = stop_.workspace_radius > 0 && v.allFinite() ? displacement_ * expSE3(v * robot_.period_s)
                                                                 : displacement_;
  if (!v.allFinite()) {
    finish(out, ServoStatus::failed, "The velocity law gave a non-finite velocity.");
  } else if (heldOut() && stage_ == stageCount() - 1) {
    finish(out, ServoStatus::workspace_limit,
           format("For the last %.0f iterations the law asked to take the camera out of the workspace radius "
                  "(%.3g m from where it started), and the servo held it on its sphere, with the feature error "
                  "at %.3g of its first value in the stage.",
                  static_cast<double>(held_run_), stop_.workspace_radius, ofStageFirst(ne.feature_error)) +
               workspaceAdvice());
  }
  if (out.finished()) {
    status_ = out.status;
    message_ = out.message;
    return out;
  }

  // The stage's error history: the stall rule's ring and the rise count.
  const double e = ne.feature_error;
  if (!recent_.empty()) {
    const double leaving = recent_[recent_next_];
    if (stage_count_ >= static_cast<long>(recent_.size()))
      older_min_ = stage_count_ == static_cast<long>(recent_.size()) ? leaving : std::min(older_min_, leaving);
    recent_[recent_next_] = e;
    recent_next_ = (recent_next_ + 1) % recent_.size();
  }
  if (!motion_.empty()) {
    Vector6d x = v;
    x.head<3>() /= z_;
    motion_[motion_next_] = x;
    motion_next_ = (motion_next_ + 1) % motion_.size();
    ++motion_count_;
  }
  rising_ = stage_count_ > 0 && e > previous_error_ ? rising_ + 1 : 0;
  // The error the law minimises, robust weights applied, per residual: an
  // occluder entering raises the recorded error while its windows weigh
  // nothing ([scene-lost]).
  const double law_e = ne.count > 0 ? ne.sum_squared_error / static_cast<double>(ne.count) : e;
  law_rising_ = stage_count_ > 0 && law_e > previous_law_error_ ? law_rising_ + 1 : 0;
  previous_law_error_ = law_e;
  stage_best_ = stage_count_ == 0 ? e : std::min(stage_best_, e);
  if (stage_count_ == 0) stage_first_ = e;
  previous_error_ = e;
  ++stage_count_;

  const int last = stageCount() - 1;
  bool switched = false;
  if (stage_ < last) {
    const bool slow = v.head<3>().norm() / z_ < rule_.translation && v.tail<3>().norm() < rule_.rotation;
    slow_switch_ = slow ? slow_switch_ + 1 : 0;
    if (heldOut()) {
      // The stage's valley lies past the workspace: the next stage starts
      // from the sphere ([workspace-hold]).
      const std::string why = format("for %.0f iterations it asked to leave the workspace radius (%.3g m) and was "
                                     "held on its sphere",
                                     static_cast<double>(held_run_), stop_.workspace_radius);
      advance(it, out, why.c_str());
      held_run_ = 0;
      switched = true;
    } else if (slow_switch_ >= rule_.patience) {
      advance(it, out, "|v|/Z and |w| stayed below the switch thresholds");
      switched = true;
    }
  }

  slow_stop_ = v.norm() < stop_.velocity ? slow_stop_ + 1 : 0;
  if (stop_.feature_error > 0 && e <= stop_.feature_error) {
    finish(out, ServoStatus::converged, format("The feature error fell to %.3g, below the tolerance %.3g.", e,
                                               stop_.feature_error));
  } else if (stop_.lost_rising_iterations > 0 && rising_ >= stop_.lost_rising_iterations &&
             law_rising_ >= stop_.lost_rising_iterations && e > stop_.lost_rising_ratio * stage_best_) {
    finish(out, ServoStatus::scene_lost,
           format("The feature error, and the law's weighted error with it, rose at each of the last %.0f "
                  "iterations, to %.3g times its best in the stage.",
                  rising_, e / stage_best_));
  } else {
    const bool settled = stop_.velocity > 0 && slow_stop_ >= stop_.velocity_patience;
    // A stage switched by the velocity rule in this step has no history yet.
    const bool stall = !switched && stalled();
    if (settled || stall) {
      if (stage_ < last) {
        advance(it, out, settled ? "the velocity settled below its tolerance" : "the feature error stalled");
        slow_stop_ = 0;
      } else if (heldLately(it)) {
        finish(out, ServoStatus::workspace_limit,
               std::string(settled ? "The velocity settled" : "The feature error stalled") +
                   format(" with the camera held on the sphere of the workspace radius (%.3g m from where it "
                          "started), with the feature error at %.3g of its first value in the stage.",
                          stop_.workspace_radius, ofStageFirst(e)) +
                   workspaceAdvice());
      } else if (settled) {
        finish(out, ServoStatus::converged,
               format("|v| stayed below %.3g for %.0f iterations.", stop_.velocity, stop_.velocity_patience));
      } else if (const int lag = oscillationLag()) {
        finish(out, ServoStatus::oscillating,
               format("The feature error improved by less than %.3g%% over the last %.0f iterations while the "
                      "velocity oscillated: ",
                      100 * stop_.stall_ratio, stop_.stall_iterations) +
                   oscillationAdvice(lag) + ".");
      } else if (!startRoll(frame, out)) {
        if (half_turn_held_)
          finish(out, ServoStatus::workspace_limit,
                 format("The feature error improved by less than %.3g%% over the last %.0f iterations, with the "
                        "stages after the first at %.2f of their first error at best: ",
                        100 * stop_.stall_ratio, stop_.stall_iterations, std::min(finish_progress_, stageProgress())) +
                     format("the view is not aligned with the desired one, and the workspace radius (%.3g m) held "
                            "the camera on its sphere earlier, where a stage ended short of its own valley (no half "
                            "turn is tried then).",
                            stop_.workspace_radius) +
                     workspaceAdvice());
        else
          finish(out, ServoStatus::stalled,
                 format("The feature error improved by less than %.3g%% over the last %.0f iterations.",
                        100 * stop_.stall_ratio, stop_.stall_iterations));
      }
    }
  }
  if (!out.finished() && iteration_ >= stop_.max_iterations) {
    const int lag = oscillationLag();
    finish(out, ServoStatus::iteration_limit,
           format("The iteration limit (%.0f) was reached", stop_.max_iterations) +
               (lag ? " while the velocity oscillated: " + oscillationAdvice(lag) : std::string()) + ".");
  }
  // An oscillation that the gain can still be lowered for: halve it, and
  // watch a whole new window before judging again.
  if (out.status == ServoStatus::running && reductions_ < stop_.oscillation.max_reductions) {
    if (const int lag = oscillationLag()) {
      gain_scale_ *= 0.5;
      ++reductions_;
      motion_count_ = 0;
      out.status = ServoStatus::gain_lowered;
      out.message = "The velocity oscillated, reversing every " + std::to_string(lag) +
                    " steps or so: the gain is halved (to " + format("%.3g", gain_scale_) +
                    " times the law's) from the next step on.";
    }
  }
  std::rotate(sent_.rbegin(), sent_.rbegin() + 1, sent_.rend());
  sent_.front() = out.velocity;
  // A later rule that stopped the servo, or the roll that starts, sent nothing.
  if (!out.finished() && !rolling_) displacement_ = next;
  last_error_ = e;
  status_ = out.status;
  message_ = out.message;
  return out;
}

// docs/derivation.md [roll-search].
bool Servo::startRoll(const Frame& frame, ServoStep& out) {
  if (!disc_ || roll_tries_ >= stop_.roll_search.tries) return false;
  ++roll_tries_;
  const auto n = static_cast<int>(std::floor(360.0 / stop_.roll_search.step_deg + 1e-9));
  std::vector<double> e(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    e[static_cast<std::size_t>(k)] = discError(frame, k * stop_.roll_search.step_deg * M_PI / 180);
  const auto best_k = static_cast<int>(std::min_element(e.begin(), e.end()) - e.begin());
  const double unturned = e.front(), best = e[static_cast<std::size_t>(best_k)];
  double turn = best_k * stop_.roll_search.step_deg;
  if (turn > 180) turn -= 360;
  std::string why;
  // docs/derivation.md [half-turn]: how much a step's turn either way raises the error.
  const double rise = n > 1 ? std::min(e[1], e.back()) / unturned : 0;
  // A sharp minimum at the unturned view is a view aligned with the desired
  // one (a perturbation, a shadow, may still make a far turn look better).
  const double q = stop_.roll_search.sharpness;
  if (q > 0 && !(rise < q)) return false;
  if (best_k != 0 && best < stop_.roll_search.ratio * unturned) {
    why = format("the view turned by %.0f deg about the principal point matches the desired one better (the first "
                 "stage's error %.3g against %.3g unturned)",
                 turn, best, unturned);
    blind_half_turn_ = false;
  } else if (const double p = stop_.roll_search.half_turn_progress,
                          progress = std::min(finish_progress_, stageProgress());
             p > 0 && q > 0 && !blind_half_turn_ && progress > p) {
    // A stage the workspace held handed over where the sphere stopped it,
    // not in its own valley: that, not a view half a turn off, is what a
    // finish that goes nowhere then points to ([workspace-hold]).
    if (held_attempt_) {
      half_turn_held_ = true;
      return false;
    }
    turn = 180;
    why = format("no turn of the view matches better, a turn by %.0f deg raises the first stage's error by a "
                 "factor of only %.2f, and the stages after the first brought their errors to %.2f of their first at "
                 "best (the view is not aligned with the desired one)",
                 stop_.roll_search.step_deg, rise, progress);
    blind_half_turn_ = true;
  } else {
    return false;
  }
  // The view turned by b is what a camera turned by -b sees.
  roll_left_ = -turn * M_PI / 180;
  roll_wait_ = static_cast<int>(std::ceil(robot_.delay_frames));
  rolling_ = true;
  out.velocity.setZero();
  out.requested.setZero();
  out.status = ServoStatus::rolling;
  out.message = "The feature error stalled; " + why +
                format(": the camera turns by %.0f deg about its optical axis, then the servo starts again from stage 1",
                       -turn) +
                " (roll search " + std::to_string(roll_tries_) + " of " + std::to_string(stop_.roll_search.tries) +
                ").";
  return true;
}

// The first stage's error on the disc of the view turned by `roll` (infinite
// where the feature is undefined on it).
double Servo::discError(const Frame& frame, double roll) {
  // A fresh copy of the first stage each time: a light tracker's or a
  // robust scale's state would otherwise follow the turns.
  const std::unique_ptr<ServoFeature> f =
      makeFeature(method_->stages.front(), disc_->camera(), frame.image.width, frame.image.height);
  Frame view = frame;
  view.depth_map = {};
  view.colour = {};
  view.constant_z = z_;
  view.image = GreyView(search_desired_.data(), frame.image.width, frame.image.height);
  try {
    f->setDesired(view);
    view.image = disc_->turned(frame.image, roll);
    const double e = f->evaluate(view).feature_error;
    return std::isfinite(e) ? e : std::numeric_limits<double>::infinity();
  } catch (const UndefinedFeature&) {
    return std::numeric_limits<double>::infinity();
  }
}

ServoStep Servo::rollStep() {
  ServoStep out;
  out.iteration = iteration_++;
  out.stage = stage_;
  out.feature_error = last_error_;
  out.gain_scale = gain_scale_;
  out.status = ServoStatus::rolling;
  if (roll_left_ != 0 || !sent_.front().isZero()) {
    // As fast as the first stage's step bound and the robot's limits allow,
    // slowing down in time for an acceleration limit.
    const double b = laws_.front().options().max_step;
    double fastest = (b > 0 ? b : 0.25) / robot_.period_s;
    if (const double a = robot_.limits.acceleration[5]; std::isfinite(a))
      fastest = std::min(fastest, std::sqrt(2 * a * std::abs(roll_left_)));
    Vector6d w = Vector6d::Zero();
    w[5] = std::clamp(roll_left_ / robot_.period_s, -fastest, fastest);
    out.requested = w;
    out.velocity = robot_.limits.any() ? limitVelocity(w, sent_.front(), robot_.period_s, robot_.limits) : w;
    roll_left_ -= out.velocity[5] * robot_.period_s;
    if (std::abs(roll_left_) < 1e-6) roll_left_ = 0;
    displacement_ = displacement_ * expSE3(out.velocity * robot_.period_s);
  } else if (roll_wait_ > 0) {
    --roll_wait_;
  }
  std::rotate(sent_.rbegin(), sent_.rbegin() + 1, sent_.rend());
  sent_.front() = out.velocity;
  if (roll_left_ == 0 && roll_wait_ == 0 && out.velocity.isZero()) {
    restartStages();
    out.message = "The roll is sent; the next frame goes to stage 1.";
  }
  if (iteration_ >= stop_.max_iterations)
    finish(out, ServoStatus::iteration_limit,
           format("The iteration limit (%.0f) was reached while the camera turned about its optical axis.",
                  stop_.max_iterations));
  status_ = out.status;
  message_ = out.message;
  return out;
}

void Servo::restartStages() {
  rolling_ = false;
  held_attempt_ = half_turn_held_ = false;
  finish_progress_ = 1;
  stage_ = 0;
  switch_iterations_.assign(stages_.size() - 1, -1);
  slow_switch_ = slow_stop_ = 0;
  for (VelocityLaw& l : laws_) l.reset();
  motion_count_ = 0;
  resetStageHistory();
}

}  // namespace histvs
