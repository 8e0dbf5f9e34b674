// The robot's loop (docs/real-robot.md): velocity and acceleration limits as
// vpRobot applies them, the simulated robot's delay, noise and jitter, the
// stability bound of the delayed loop (docs/derivation.md [delay-stability])
// on a loop whose interaction is exact, the servo's delay predictor and its
// oscillation rule, and closed loops on the simulator judged on the true
// pose.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>
#include <opencv2/core.hpp>

#include "histvs/error.hpp"
#include "histvs/opencv_interop.hpp"
#include "histvs/report.hpp"
#include "histvs/servo.hpp"
#include "histvs/velocity_limits.hpp"
#include "histvs_sim/plant/simulated_robot.hpp"
#include "histvs_sim/scenarios/scenario.hpp"
#include "histvs_sim/scenarios/scenario_run.hpp"

using namespace histvs;

namespace {

Vector6d twist(double vx, double vy, double vz, double wx, double wy, double wz) {
  Vector6d v;
  v << vx, vy, vz, wx, wy, wz;
  return v;
}

template <class F>
void expectMessage(F&& f, const std::string& part) {
  try {
    f();
    FAIL() << "no exception; expected one naming '" << part << "'";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(VelocityLimits, SaturationScalesTheWholeTwistAsVpRobotDoes) {
  const VelocityLimits l = VelocityLimits::visp();
  // vz is 2x its bound, wz 1.5x: vpRobot scales everything by 1/2.
  const Vector6d v = twist(0.1, -0.05, 0.4, 0.2, 0, -1.05);
  const Vector6d s = saturateVelocity(v, l.velocity);
  EXPECT_NEAR((s - 0.5 * v).norm(), 0, 1e-15);
  EXPECT_NEAR(s(2), 0.2, 1e-15);
  // Within the bounds nothing changes, to the bit.
  const Vector6d w = twist(0.19, 0, -0.2, 0.69, 0, 0);
  EXPECT_EQ(saturateVelocity(w, l.velocity), w);
}

TEST(VelocityLimits, AccelerationBoundsTheChangeAndKeepsItsDirection) {
  VelocityLimits l = VelocityLimits::visp();
  l.acceleration = twist(1, 1, 1, 2, 2, 2);
  const Vector6d previous = twist(0.1, 0, 0, 0, 0, 0);
  // The target's change: (-0.2, 0.1, ...) over 0.04 s; vx may change by 0.04.
  const Vector6d target = twist(-0.1, 0.1, 0, 0, 0, 0);
  const Vector6d v = limitVelocity(target, previous, 0.04, l);
  const Vector6d change = v - previous;
  EXPECT_NEAR(std::abs(change(0)), 0.04, 1e-15);
  EXPECT_NEAR(change(1) / change(0), (target - previous)(1) / (target - previous)(0), 1e-12);
  // A target beyond the velocity bounds is saturated first.
  l.acceleration.setConstant(std::numeric_limits<double>::infinity());
  EXPECT_NEAR(limitVelocity(twist(1, 0, 0, 0, 0, 0), Vector6d::Zero(), 0.04, l)(0), 0.2, 1e-15);
}

TEST(VelocityLimits, ABoundThatIsNotPositiveGetsASentence) {
  VelocityLimits l;
  l.velocity(4) = 0;
  expectMessage([&] { l.validate(); }, "wy");
  RobotModel r;
  r.delay_frames = -1;
  expectMessage([&] { r.validate(); }, "delay");
}

TEST(SimulatedRobot, TheIdealRobotAppliesEachVelocityAtOnceExactly) {
  sim::SimulatedRobot robot;
  const Vector6d v = twist(0.1, -0.2, 0.05, 0.3, -0.1, 0.2);
  EXPECT_TRUE(robot.advance(v, 0.04).isApprox(expSE3(v * 0.04), 0));
}

TEST(SimulatedRobot, AFrameOfDelayAppliesEachVelocityOnePeriodLate) {
  sim::RobotOptions o;
  o.delay_frames = 1;
  sim::SimulatedRobot robot(o);
  const Vector6d v1 = twist(0.1, 0, 0, 0, 0, 0.2), v2 = twist(0, 0.1, 0, 0.1, 0, 0);
  EXPECT_TRUE(robot.advance(v1, 0.04).isApprox(Pose::Identity(), 1e-15));
  EXPECT_TRUE(robot.advance(v2, 0.04).isApprox(expSE3(v1 * 0.04), 1e-14));
  EXPECT_TRUE(robot.advance(Vector6d::Zero(), 0.04).isApprox(expSE3(v2 * 0.04), 1e-14));
}

TEST(SimulatedRobot, AFractionalDelaySplitsThePeriod) {
  sim::RobotOptions o;
  o.delay_frames = 0.25;
  sim::SimulatedRobot robot(o);
  const Vector6d v1 = twist(0.1, 0, 0, 0, 0, 0), v2 = twist(0, 0.2, 0, 0, 0, 0);
  // A quarter of the first period at rest, then v1; then a quarter of v1 and v2.
  EXPECT_NEAR((robot.advance(v1, 0.04).translation() - Eigen::Vector3d(0.1 * 0.03, 0, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((robot.advance(v2, 0.04).translation() - Eigen::Vector3d(0.1 * 0.01, 0.2 * 0.03, 0)).norm(), 0, 1e-15);
}

TEST(SimulatedRobot, ItSaturatesJittersAndTracksWithTheRelativeErrorItIsGiven) {
  sim::RobotOptions o;
  o.limits = VelocityLimits::visp();
  sim::SimulatedRobot saturating(o);
  EXPECT_NEAR(saturating.advance(twist(1, 0, 0, 0, 0, 0), 0.04).translation()(0), 0.2 * 0.04, 1e-15);

  o = {};
  o.period_jitter = 0.2;
  sim::SimulatedRobot jittering(o);
  double shortest = 1, longest = 0;
  for (int k = 0; k < 200; ++k) {
    const double t0 = jittering.time();
    jittering.advance(twist(0.1, 0, 0, 0, 0, 0), 0.04);
    shortest = std::min(shortest, jittering.time() - t0);
    longest = std::max(longest, jittering.time() - t0);
  }
  EXPECT_GE(shortest, 0.04 * 0.8 - 1e-15);
  EXPECT_LE(longest, 0.04 * 1.2 + 1e-15);
  EXPECT_LT(shortest, 0.04 * 0.85);
  EXPECT_GT(longest, 0.04 * 1.15);

  o = {};
  o.actuation_noise = 0.05;
  sim::SimulatedRobot noisy(o);
  double sum = 0, squares = 0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const double r = noisy.advance(twist(0.1, 0, 0, 0, 0, 0), 0.04).translation()(0) / (0.1 * 0.04) - 1;
    sum += r;
    squares += r * r;
  }
  EXPECT_NEAR(sum / n, 0, 0.005);
  EXPECT_NEAR(std::sqrt(squares / n), 0.05, 0.005);
}

// A feature whose error is the state of a linear plant: e = x, H = I, g = x,
// so that Gauss-Newton with gain lambda gives v = -lambda x and the plant
// x <- x + (motion over the period) closes the loop e_{k+1} = e_k - lambda T
// e_{k-d} of docs/derivation.md [delay-stability] exactly (translations only).
class LinearFeature : public ServoFeature {
 public:
  // The error is the camera's position x less the stage's own goal.
  explicit LinearFeature(const Eigen::Vector3d* x, const Eigen::Vector3d& goal = Eigen::Vector3d::Zero())
      : x_(x), goal_(goal) {}
  void setDesired(const Frame&) override {}
  NormalEquations evaluate(const Frame&) override {
    NormalEquations ne;
    ne.H = Matrix6d::Identity();
    ne.g.head<3>() = *x_ - goal_;
    ne.feature_error = (*x_ - goal_).squaredNorm();
    return ne;
  }
  std::string name() const override { return "linear"; }

 private:
  const Eigen::Vector3d* x_;
  Eigen::Vector3d goal_;
};

struct LinearLoop {
  int iterations = 0;
  double final_error = 0;  // |x| at the end
  ServoStatus status = ServoStatus::running;
  std::string message;
  int gain_lowered = 0;
};

// The linear loop with the robot's delay, the gain lambda T (T = 0.04 s),
// the delay the servo is told and the oscillation rule's halvings.
LinearLoop runLinear(double delay, double gain, double told_delay, int reductions, int max_iterations = 600,
                     bool stall = true) {
  Eigen::Vector3d x(0.01, -0.02, 0.015);
  ControlOptions c;
  c.law = ControlLaw::gauss_newton;
  c.lambda = gain / 0.04;
  StopRules stop;
  stop.lost_untextured = 0;
  stop.lost_rising_iterations = 0;
  stop.velocity = 1e-9;
  stop.max_iterations = max_iterations;
  if (!stall) stop.stall_iterations = 0;
  stop.oscillation.max_reductions = reductions;
  // The error is |x|^2: the rule's amplitude compares |x| per period, Z = 1.
  RobotModel told;
  told.delay_frames = told_delay;
  std::vector<std::unique_ptr<ServoFeature>> stages;
  stages.push_back(std::make_unique<LinearFeature>(&x));
  Servo servo(std::move(stages), c, SwitchRule{}, stop, "linear", told);
  cv::Mat image(8, 8, CV_8UC1, cv::Scalar(0));
  servo.setDesired({greyView(image), {}, 1.0});
  sim::RobotOptions ro;
  ro.delay_frames = delay;
  sim::SimulatedRobot robot(ro);
  LinearLoop out;
  for (;;) {
    const ServoStep s = servo.step({greyView(image), {}, 1.0});
    ++out.iterations;
    out.gain_lowered += s.status == ServoStatus::gain_lowered;
    if (s.finished()) {
      out.status = s.status;
      out.message = s.message;
      break;
    }
    x += robot.advance(s.velocity, 0.04).translation();
    if (!x.allFinite() || x.norm() > 1e6) break;
  }
  out.final_error = x.norm();
  return out;
}

TEST(DelayStability, TheLoopHoldsBelowTheBoundAndNotAboveIt) {
  // docs/derivation.md [delay-stability]: lambda T < 2 sin(pi / (2 (2 d + 1))).
  for (int d = 0; d <= 3; ++d) {
    const double bound = 2 * std::sin(M_PI / (2 * (2 * d + 1)));
    const LinearLoop below = runLinear(d, 0.93 * bound, 0, 0, 3000, false);
    EXPECT_LT(below.final_error, 1e-6) << "delay " << d << ": " << below.message;
    const LinearLoop above = runLinear(d, 1.07 * bound, 0, 0, 600, false);
    EXPECT_GT(above.final_error, 0.1) << "delay " << d << ": " << above.message;
  }
}

TEST(DelayStability, TheDefaultGainHoldsWithUpToTwoPeriodsOfDelayAndRoomForAnInteractionOff) {
  const double g = ControlOptions{}.lambda * 0.04;
  for (int d = 0; d <= 2; ++d) {
    const double bound = 2 * std::sin(M_PI / (2 * (2 * d + 1)));
    EXPECT_LT(1.5 * g, bound) << "delay " << d;
  }
}

TEST(DelayPredictor, ToldItsDelayTheServoConvergesAsFastAsWithoutOne) {
  // At lambda T = 0.6 a delay the servo is not told slows the loop (a root of
  // modulus 0.78 a frame late, 0.99 two frames late, against 0.4 without).
  const LinearLoop none = runLinear(0, 0.6, 0, 0);
  ASSERT_EQ(none.status, ServoStatus::converged) << none.message;
  for (double d : {1.0, 2.0, 0.5, 1.5}) {
    const LinearLoop told = runLinear(d, 0.6, d, 0);
    EXPECT_EQ(told.status, ServoStatus::converged) << told.message;
    EXPECT_LE(told.iterations, none.iterations + static_cast<int>(std::ceil(d)) + 1) << "delay " << d;
    const LinearLoop untold = runLinear(d, 0.6, 0, 0, 600, false);
    EXPECT_GT(untold.iterations, (d < 1 ? 1.2 : 1.5) * told.iterations) << "delay " << d;
  }
  // Where the deadbeat gain oscillates for ever a frame late, the predictor makes it converge.
  EXPECT_EQ(runLinear(1, 1.0, 1, 0).status, ServoStatus::converged);
}

TEST(OscillationRule, AnOscillatingLoopLowersItsGainAndConverges) {
  // lambda T = 1 a frame late: the loop's bound, an oscillation of period 6.
  const LinearLoop reported = runLinear(1, 1.0, 0, 0);
  EXPECT_EQ(reported.status, ServoStatus::oscillating) << reported.message;
  EXPECT_NE(reported.message.find("every 3 steps"), std::string::npos) << reported.message;
  EXPECT_NE(reported.message.find("about 1 period(s) of delay"), std::string::npos) << reported.message;
  EXPECT_NE(reported.message.find("lower lambda"), std::string::npos) << reported.message;

  const LinearLoop lowered = runLinear(1, 1.0, 0, 3);
  EXPECT_EQ(lowered.status, ServoStatus::converged) << lowered.message;
  EXPECT_GE(lowered.gain_lowered, 1);
  EXPECT_LT(lowered.final_error, 1e-6);
  // Three periods of delay oscillate at the default gain; halving it converges.
  const LinearLoop three = runLinear(3, 0.3 * 1.6, 0, 3);
  EXPECT_EQ(three.status, ServoStatus::converged) << three.message;
  EXPECT_GE(three.gain_lowered, 1);
}

TEST(OscillationRule, AConvergingLoopNeverLowersItsGain) {
  for (int d = 0; d <= 2; ++d) {
    const LinearLoop l = runLinear(d, 0.3, 0, 3);
    EXPECT_EQ(l.gain_lowered, 0) << "delay " << d;
    EXPECT_EQ(l.status, ServoStatus::converged) << l.message;
  }
}

// Velocities that reverse at random with a tiny amplitude, a noise floor:
// not an oscillation.
class NoiseFloor : public ServoFeature {
 public:
  void setDesired(const Frame&) override {}
  NormalEquations evaluate(const Frame&) override {
    NormalEquations ne;
    ne.H = Matrix6d::Identity();
    state_ = state_ * 6364136223846793005ull + 1442695040888963407ull;
    ne.g(0) = (static_cast<double>(state_ >> 11) * 0x1.0p-53 - 0.5) * 1e-7;
    ne.feature_error = 1.0;
    return ne;
  }
  std::string name() const override { return "noise"; }

 private:
  unsigned long long state_ = 1;
};

TEST(OscillationRule, ANoiseFloorStallsWithoutLoweringTheGain) {
  StopRules stop;
  stop.lost_untextured = 0;
  stop.velocity = 0;
  std::vector<std::unique_ptr<ServoFeature>> stages;
  stages.push_back(std::make_unique<NoiseFloor>());
  ControlOptions c;
  c.law = ControlLaw::gauss_newton;
  Servo servo(std::move(stages), c, SwitchRule{}, stop);
  cv::Mat image(8, 8, CV_8UC1, cv::Scalar(0));
  servo.setDesired({greyView(image), {}, 1.0});
  ServoStep s;
  do {
    s = servo.step({greyView(image), {}, 1.0});
    EXPECT_NE(s.status, ServoStatus::gain_lowered) << s.message;
  } while (!s.finished());
  EXPECT_EQ(s.status, ServoStatus::stalled) << s.message;
}

TEST(ServoLimits, TheServoKeepsItsOutputWithinTheRobotsLimitsAndReportsWhatItAskedFor) {
  Eigen::Vector3d x(0.5, -0.2, 0.1);
  ControlOptions c;
  c.law = ControlLaw::gauss_newton;
  StopRules stop;
  stop.lost_untextured = 0;
  RobotModel robot;
  robot.limits = VelocityLimits::visp();
  robot.limits.acceleration.setConstant(1.0);
  std::vector<std::unique_ptr<ServoFeature>> stages;
  stages.push_back(std::make_unique<LinearFeature>(&x));
  Servo servo(std::move(stages), c, SwitchRule{}, stop, "linear", robot);
  cv::Mat image(8, 8, CV_8UC1, cv::Scalar(0));
  servo.setDesired({greyView(image), {}, 1.0});
  Vector6d previous = Vector6d::Zero();
  for (int k = 0; k < 40; ++k) {
    const ServoStep s = servo.step({greyView(image), {}, 1.0});
    EXPECT_LE(s.velocity.cwiseAbs().maxCoeff(), 0.2 + 1e-15);
    EXPECT_LE((s.velocity - previous).cwiseAbs().maxCoeff(), 1.0 * 0.04 + 1e-12);
    // Where the acceleration bound does not bind, the direction the law asked for survives the velocity bound.
    if ((s.velocity - previous).cwiseAbs().maxCoeff() < 0.9 * 0.04) {
      EXPECT_NEAR(s.velocity.normalized().dot(s.requested.normalized()), 1.0, 1e-9);
    }
    previous = s.velocity;
    x += s.velocity.head<3>() * 0.04;
  }
}

// The linear loop in a workspace ball: one stage per goal (the last one
// the true goal, 0), a Gauss-Newton law, vpRobot's limits, the robot
// applying each velocity `delay` periods after it is sent.
struct HeldRun {
  ServoStep last;
  Eigen::Vector3d x;
  int steps = 0;
  double farthest = 0;   // from the start, while it ran and after
  double at_switch = -1; // the distance from the start at the last stage switch
  std::string switch_message;
};

HeldRun runHeld(const Eigen::Vector3d& start, const std::vector<Eigen::Vector3d>& goals, StopRules stop,
                const SwitchRule& rule, double delay, int max_steps) {
  HeldRun out;
  out.x = start;
  ControlOptions c;
  c.law = ControlLaw::gauss_newton;
  stop.lost_untextured = 0;
  RobotModel robot;
  robot.limits = VelocityLimits::visp();
  robot.delay_frames = delay;
  std::vector<std::unique_ptr<ServoFeature>> stages;
  for (const Eigen::Vector3d& g : goals) stages.push_back(std::make_unique<LinearFeature>(&out.x, g));
  Servo servo(std::move(stages), c, rule, stop, "linear", robot);
  cv::Mat image(8, 8, CV_8UC1, cv::Scalar(0));
  servo.setDesired({greyView(image), {}, 1.0});
  std::vector<Vector6d> pending(static_cast<std::size_t>(delay), Vector6d::Zero());
  for (; out.steps < max_steps && !out.last.finished(); ++out.steps) {
    out.last = servo.step({greyView(image), {}, 1.0});
    if (out.last.status == ServoStatus::stage_switched) {
      out.at_switch = (out.x - start).norm();
      out.switch_message = out.last.message;
    }
    pending.push_back(out.last.velocity);
    out.x += pending.front().head<3>() * 0.04;
    pending.erase(pending.begin());
    out.farthest = std::max(out.farthest, (out.x - start).norm());
  }
  for (const Vector6d& v : pending) {
    out.x += v.head<3>() * 0.04;
    out.farthest = std::max(out.farthest, (out.x - start).norm());
  }
  return out;
}

TEST(WorkspaceLimit, TheServoHoldsTheCameraOnItsSphereAndStopsThere) {
  // The linear loop's goal is 0.55 m from the start; a radius of 0.2 m
  // holds the camera on the sphere's inside, by the servo's own account of
  // the velocities it sent, which is the camera's here (no noise); the law
  // pushes straight out, nothing is left to send, and the velocity settles
  // there.
  for (const double delay : {0.0, 1.0}) {
    const Eigen::Vector3d start(0.5, -0.2, 0.1);
    StopRules stop;
    stop.workspace_radius = 0.2;
    const HeldRun r = runHeld(start, {Eigen::Vector3d::Zero()}, stop, SwitchRule{}, delay, 200);
    EXPECT_EQ(r.last.status, ServoStatus::workspace_limit) << r.last.message;
    EXPECT_NE(r.last.message.find(
                  "The velocity settled with the camera held on the sphere of the workspace radius (0.2 m"),
              std::string::npos)
        << r.last.message;
    EXPECT_LE(r.farthest, 0.2 + 1e-12) << "delay " << delay;
    EXPECT_NEAR((r.x - start).norm(), 0.2, 1e-9) << "delay " << delay;  // on the sphere, not short of it
    EXPECT_LT(r.steps, 60) << "delay " << delay;  // 0.2 m at 0.2 m/s is 25 periods, then the settle rule's 3
  }
  StopRules bad;
  bad.workspace_radius = -0.1;
  expectMessage([&] { bad.validate(); }, "workspace_radius must be finite and non-negative");
}

TEST(WorkspaceLimit, AStageWhoseGoalLiesPastTheSphereHandsOverOnItAndTheNextConverges) {
  // Stage 1's own goal is 0.5 m off along y, the true goal (stage 2's) 5 cm
  // from the start: stage 1 slides out until the sphere of 0.1 m holds it,
  // then, its law still asking to leave, hands over, and stage 2 comes back
  // to the goal without the camera ever leaving the ball. The switch rule
  // is off so that the hold is what hands over.
  for (const double delay : {0.0, 1.0}) {
    const Eigen::Vector3d start(0.03, -0.04, 0.0);
    StopRules stop;
    stop.velocity_patience = 100;  // the hold, not the settle rule, ends stage 1
    stop.workspace_radius = 0.1;
    SwitchRule rule;
    rule.translation = rule.rotation = 0;
    const HeldRun r =
        runHeld(start, {Eigen::Vector3d(0.2, 0.5, 0.0), Eigen::Vector3d::Zero()}, stop, rule, delay, 600);
    EXPECT_NE(r.switch_message.find("asked to leave the workspace radius (0.1 m) and was held on its sphere"),
              std::string::npos)
        << r.switch_message;
    EXPECT_GT(r.at_switch, 0.099) << "delay " << delay;
    EXPECT_LE(r.farthest, 0.1 + 1e-12) << "delay " << delay;
    EXPECT_TRUE(r.last.status == ServoStatus::stalled || r.last.status == ServoStatus::converged) << r.last.message;
    EXPECT_LT(r.x.norm(), 1e-4) << "delay " << delay;
  }
}

TEST(WorkspaceLimit, AFinishThatGoesNowhereAfterAHoldIsNotHalfTurned) {
  // Draw 72 of paper-6dof at 10 cm / 10 deg (seed 1), a frame late within
  // vpRobot's limits: its first stage's detour takes it 0.22 m from the
  // start. Held in a ball of 0.1 m, the stage hands over on the sphere, the
  // finish does not close; the half turn, which without the ball would
  // send the stages round again from a camera turned by 180 deg, is not
  // tried, and the run ends on the workspace's status, in the ball.
  sim::Scenario s = sim::scenario("paper-6dof");
  s.init << -0.0376062693, -0.0883377744, 0.00423413393, 5.53476128 * M_PI / 180, -5.7538916 * M_PI / 180,
      -0.454715896 * M_PI / 180;
  s.robot.robot.limits = VelocityLimits::visp();
  s.robot.robot.delay_frames = 1;
  s.stop.workspace_radius = 0.1;
  const sim::ScenarioRun run = sim::runScenario(s);
  EXPECT_EQ(run.summary.termination, ServoStatus::workspace_limit) << run.summary.message;
  EXPECT_FALSE(run.summary.success);
  EXPECT_LE(run.reach_m, 0.1 + 1e-9);
  for (const IterationRecord& r : run.summary.records)
    ASSERT_NE(r.status, ServoStatus::rolling) << "iteration " << r.iteration;
}

TEST(WorkspaceLimit, ARadiusTheRunStaysInsideChangesNothing) {
  sim::Scenario s = sim::scenario("paper-6dof");
  s.robot.robot.limits = VelocityLimits::visp();
  s.robot.robot.delay_frames = 1;
  s.robot.servo_delay_frames = 1;
  const sim::ScenarioRun free = sim::runScenario(s);
  s.stop.workspace_radius = 1.0;
  const sim::ScenarioRun bounded = sim::runScenario(s);
  ASSERT_EQ(free.summary.records.size(), bounded.summary.records.size());
  for (std::size_t k = 0; k < free.summary.records.size(); ++k)
    ASSERT_EQ(free.summary.records[k].velocity, bounded.summary.records[k].velocity) << "iteration " << k;
  EXPECT_EQ(bounded.summary.termination, free.summary.termination);
  // A radius the goal lies outside of holds the camera inside it, and the
  // run ends there, short of the goal, on the plant's own account too.
  const double offset = s.init.head<3>().norm();
  s.stop.workspace_radius = 0.5 * offset;
  const sim::ScenarioRun stopped = sim::runScenario(s);
  EXPECT_EQ(stopped.summary.termination, ServoStatus::workspace_limit) << stopped.summary.message;
  EXPECT_FALSE(stopped.summary.success);
  EXPECT_LE(stopped.reach_m, 0.5 * offset + 1e-9);
  EXPECT_GT(stopped.reach_m, 0.45 * offset);
  EXPECT_GE(stopped.travel_m, stopped.reach_m);
}

// The preset's servo from its offset, with the robot set up as given;
// judged on the true pose.
sim::ScenarioRun robotRun(const sim::RobotSetup& robot, const std::string& name = "paper-6dof") {
  sim::Scenario s = sim::scenario(name);
  s.robot = robot;
  return sim::runScenario(s);
}

void expectPrecise(const ServoSummary& r, const std::string& what) {
  EXPECT_LT(r.final_error.translation_m, 1e-4) << what << ": " << r.briefReport() << " " << r.message;
  EXPECT_LT(r.final_error.rotation_deg, 0.01) << what << ": " << r.briefReport() << " " << r.message;
}

TEST(RobotLoop, TheDefaultConvergesAFrameOrTwoLateWithVispsLimits) {
  sim::RobotSetup r;
  r.robot.limits = VelocityLimits::visp();
  const sim::ScenarioRun none = robotRun(r);
  expectPrecise(none.summary, "no delay");
  for (double d : {1.0, 2.0}) {
    r.robot.delay_frames = d;
    const sim::ScenarioRun run = robotRun(r);
    expectPrecise(run.summary, "delay " + std::to_string(d));
    for (const IterationRecord& rec : run.summary.records) ASSERT_LE(rec.velocity.cwiseAbs().maxCoeff(), 0.7 + 1e-12);
  }
  // Told its delay, it needs at most 1.5 times the iterations it needs without one.
  r.robot.delay_frames = 1;
  r.servo_delay_frames = 1;
  const sim::ScenarioRun told = robotRun(r);
  expectPrecise(told.summary, "told its delay");
  EXPECT_LE(told.summary.iterations, 1.5 * none.summary.iterations);
}

TEST(RobotLoop, ItHoldsWithTheCameraAndTheDepthOffAFrameLate) {
  sim::RobotSetup r;
  r.robot.limits = VelocityLimits::visp();
  r.robot.delay_frames = 1;
  r.calibration.focal = 0.05;
  r.calibration.u0_px = 5;
  r.calibration.v0_px = -5;
  r.calibration.depth = 0.3;
  const ServoSummary s = robotRun(r).summary;
  EXPECT_LT(s.final_error.translation_m, 1e-3) << s.briefReport() << " " << s.message;
  EXPECT_LT(s.final_error.rotation_deg, 0.1) << s.briefReport() << " " << s.message;
  r.calibration.focal = -0.05;
  r.calibration.depth = -0.3;
  const ServoSummary t = robotRun(r).summary;
  EXPECT_LT(t.final_error.translation_m, 1e-3) << t.briefReport() << " " << t.message;
}

TEST(RobotLoop, TheDeadbeatLawAFrameLateLowersItsGainInsteadOfOscillating) {
  sim::Scenario s = sim::scenario("paper-6dof");
  editLaws(s.method, [](ControlOptions& c) {
    c.lambda = 25;
    c.mu = 1e-3;
  });
  s.robot.robot.delay_frames = 1;
  s.robot.robot.limits = VelocityLimits::visp();
  const ServoSummary lowered = sim::runScenario(s).summary;
  expectPrecise(lowered, "deadbeat, a frame late");
  bool any = false;
  for (const IterationRecord& r : lowered.records) any = any || r.status == ServoStatus::gain_lowered;
  EXPECT_TRUE(any);
  s.stop.oscillation.max_reductions = 0;
  const ServoSummary reported = sim::runScenario(s).summary;
  EXPECT_EQ(reported.termination, ServoStatus::oscillating) << reported.message;
  EXPECT_GT(reported.final_error.translation_m, 1e-3);
}

}  // namespace
