// The servo object: a loop of one's own that calls step() gets runServo's
// trajectory exactly; stages switch, the law adapts and the run ends by the
// servo's own rules, each with its status and sentence; a view that leaves
// the scene is caught; bad use gets a sentence.
#include <gtest/gtest.h>

#include <memory>
#include <opencv2/core.hpp>

#include "histvs/error.hpp"
#include "histvs/opencv_interop.hpp"
#include "histvs/report.hpp"
#include "histvs/servo.hpp"
#include "histvs_sim/plant/simulated_plant.hpp"
#include "histvs_sim/scenarios/scenario_run.hpp"

using namespace histvs;

namespace {

// A stage whose error and normal equations are scripted: error[i] at its
// i-th evaluation, and a gradient that gives a velocity of |v| = speed[i];
// with `weighted`, the law's weighted error per residual weighted[i].
class Scripted : public ServoFeature {
 public:
  Scripted(std::vector<double> error, std::vector<double> speed, std::vector<double> weighted = {})
      : error_(std::move(error)), speed_(std::move(speed)), weighted_(std::move(weighted)) {}
  void setDesired(const Frame&) override { n = 0; }
  NormalEquations evaluate(const Frame&) override {
    const auto i = static_cast<std::size_t>(n++);
    NormalEquations ne;
    ne.H = Matrix6d::Identity();
    ne.g(0) = speed_[std::min(i, speed_.size() - 1)];  // GN with lambda 1: v = -g
    ne.feature_error = error_[std::min(i, error_.size() - 1)];
    if (!weighted_.empty()) {
      ne.count = 1;
      ne.sum_squared_error = weighted_[std::min(i, weighted_.size() - 1)];
    }
    return ne;
  }
  std::string name() const override { return "scripted"; }
  int n = 0;

 private:
  std::vector<double> error_, speed_, weighted_;
};

ControlOptions gaussNewton() {
  ControlOptions c;
  c.law = ControlLaw::gauss_newton;
  c.lambda = 1;
  return c;
}

cv::Mat textured() {
  cv::Mat m(240, 320, CV_8UC1);
  cv::randu(m, 0, 255);
  return m;
}

Frame frameOf(const cv::Mat& m) { return {greyView(m), {}, 1.0}; }

// The scenario's plant and servo, as runScenario builds them.
struct Loop {
  explicit Loop(const sim::Scenario& s)
      : plant(sim::makeRenderer(s.scene, label), s.scene.camera, s.scene.width, s.scene.height, cdMo(s),
              poseFromVector(s.init), s.scene.constant_z),
        servo(s.method, s.scene.camera, s.scene.width, s.scene.height, s.stop) {
    plant.setPerturbations(s.perturb);
    const sim::Rendering& rd = plant.renderAt(cdMo(s));
    desired = rd.image.clone();
    depth = rd.depth.clone();
    servo.setDesired({greyView(desired), depthView(depth), s.scene.constant_z});
  }
  static Pose cdMo(const sim::Scenario& s) {
    Vector6d d;
    d << 0, 0, s.scene.distance_m, 0, 0, 0;
    return poseFromVector(d);
  }
  std::string label;
  sim::SimulatedPlant plant;
  Servo servo;
  cv::Mat desired, depth;
};

}  // namespace

TEST(Servo, AHandWrittenLoopGetsRunServosTrajectoryBitForBit) {
  // Adaptive damping on paper-6dof (the law's state must live in the servo
  // too), robust weights and an occluder on paper-occlusion.
  for (const auto& [name, adaptive] : {std::pair<const char*, bool>{"paper-6dof", true}, {"paper-occlusion", false}}) {
    sim::Scenario s = sim::scenario(name);
    s.method.control.adaptive_mu = adaptive;
    s.method.control.mu = adaptive ? 0.1 : s.method.control.mu;
    const sim::ScenarioRun reference = sim::runScenario(s);
    ASSERT_TRUE(reference.summary.success) << name << ": " << reference.summary.briefReport();

    Loop loop(s);
    std::vector<ServoStep> steps;
    for (;;) {
      const ServoStep st = loop.servo.step(loop.plant.observe());
      steps.push_back(st);
      if (st.finished()) break;
      loop.plant.actuate(st.velocity, s.loop.dt);
    }
    const auto& records = reference.summary.records;
    ASSERT_EQ(steps.size(), records.size()) << name;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      ASSERT_EQ(steps[i].velocity, records[i].velocity) << name << " iteration " << i;
      ASSERT_EQ(steps[i].feature_error, records[i].feature_error) << name << " iteration " << i;
      ASSERT_EQ(steps[i].stage, records[i].stage) << name << " iteration " << i;
      ASSERT_EQ(steps[i].status, records[i].status) << name << " iteration " << i;
    }
    EXPECT_EQ(steps.back().status, reference.summary.termination);
    EXPECT_EQ(steps.back().message, reference.summary.message);
    EXPECT_EQ(loop.servo.switchIterations(), reference.summary.switch_iterations);
    EXPECT_EQ(poseError(loop.plant.cdMc()).translation_m, reference.summary.final_error.translation_m);
    if (adaptive) {
      // The adaptive damping moved: it is the servo's, not the caller's.
      double lo = 1e9, hi = 0;
      for (const ServoStep& st : steps) lo = std::min(lo, st.mu), hi = std::max(hi, st.mu);
      EXPECT_LT(lo, 0.1 * hi) << name;
    }
  }
}

TEST(Servo, TheStallRuleSwitchesStagesInAUsersLoop) {
  // A switch rule that never fires on the velocity: only the stall rule can
  // take the servo to its photometric stage, as in a ViSP loop where the
  // velocity never drops below the thresholds. No velocity tolerance either,
  // so that the stall rule also ends the last stage: at the goal, 8-bit noise
  // sets |v| near 1e-5, and whether it stays under that for 3 iterations
  // before the error stalls turns on float rounding in the passes (a change
  // of 1e-6 relative in the histogram pass flipped it).
  sim::Scenario s = sim::scenario("paper-6dof");
  s.method.switch_rule.translation = s.method.switch_rule.rotation = 0;
  s.stop.velocity = 0;
  Loop loop(s);
  ServoStep st;
  std::string switch_message;
  do {
    st = loop.servo.step(loop.plant.observe());
    if (st.status == ServoStatus::stage_switched) switch_message = st.message;
    if (!st.finished()) loop.plant.actuate(st.velocity, s.loop.dt);
  } while (!st.finished());
  EXPECT_EQ(st.stage, 1);
  EXPECT_GT(loop.servo.switchIterations()[0], 0);
  EXPECT_NE(switch_message.find("stalled"), std::string::npos) << switch_message;
  EXPECT_EQ(st.status, ServoStatus::stalled) << st.message;
  EXPECT_TRUE(st.velocity.isZero());
  const PoseError e = poseError(loop.plant.cdMc());
  EXPECT_LT(e.translation_m, 1e-4);
  EXPECT_LT(e.rotation_deg, 0.01);
}

TEST(Servo, StagesRunInOrderAndRecordTheirSwitches) {
  std::vector<std::unique_ptr<ServoFeature>> stages;
  std::vector<Scripted*> probes;
  // Stage 1 is slow at once; stage 2 never is, and stalls; stage 3 settles.
  for (auto [error, speed] : {std::pair<std::vector<double>, std::vector<double>>{{1.0}, {1.0, 0, 0}},
                              {{1.0}, {1.0}},
                              {{1.0}, {0.0}}}) {
    auto p = std::make_unique<Scripted>(error, speed);
    probes.push_back(p.get());
    stages.push_back(std::move(p));
  }
  SwitchRule rule;
  rule.patience = 2;
  StopRules stop;
  stop.stall_iterations = 3;
  stop.lost_untextured = 0;
  Servo servo(std::move(stages), gaussNewton(), rule, stop);
  const cv::Mat image = textured();
  EXPECT_THROW(servo.step(frameOf(image)), InvalidArgument);  // no desired frame yet
  servo.setDesired(frameOf(image));
  std::vector<ServoStatus> statuses;
  ServoStep st;
  do {
    st = servo.step(frameOf(image));
    statuses.push_back(st.status);
  } while (!st.finished());
  // Stage 1: fast, slow, slow: switch after iteration 2. Stage 2: a flat
  // error stalls after 2 x 3 iterations (3..8). Stage 3: |v| = 0 for 3
  // iterations (9..11): converged.
  EXPECT_EQ(servo.switchIterations(), (std::vector<int>{3, 9}));
  EXPECT_EQ(probes[0]->n, 3);
  EXPECT_EQ(probes[1]->n, 6);
  EXPECT_EQ(probes[2]->n, 3);
  EXPECT_EQ(statuses[2], ServoStatus::stage_switched);
  EXPECT_EQ(statuses[8], ServoStatus::stage_switched);
  EXPECT_EQ(st.status, ServoStatus::converged);
  EXPECT_EQ(st.iteration, 11);
  EXPECT_EQ(servo.status(), ServoStatus::converged);
  EXPECT_FALSE(servo.message().empty());
  // A stopped servo says so, and starts again from setDesired.
  try {
    servo.step(frameOf(image));
    ADD_FAILURE() << "step after the end did not throw";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("setDesired"), std::string::npos) << e.what();
  }
  servo.setDesired(frameOf(image));
  EXPECT_EQ(servo.stage(), 0);
  EXPECT_EQ(servo.step(frameOf(image)).status, ServoStatus::running);
  const nlohmann::json j = toJson(servo);
  EXPECT_EQ(j["method"]["stages"].size(), 3u);
}

TEST(Servo, AViewThatLeavesTheSceneIsReportedAndStopped) {
  std::vector<std::unique_ptr<ServoFeature>> one;
  one.push_back(std::make_unique<Scripted>(std::vector<double>{1.0}, std::vector<double>{1.0}));
  Servo servo(std::move(one), gaussNewton(), SwitchRule{});
  const cv::Mat scene = textured();
  servo.setDesired(frameOf(scene));
  EXPECT_EQ(servo.step(frameOf(scene)).status, ServoStatus::running);
  // Half of the view sees the black background: 50% without texture
  // against 0% in the desired view, over the 30% allowed.
  cv::Mat half = scene.clone();
  half(cv::Rect(0, 0, 160, 240)).setTo(0);
  const ServoStep st = servo.step(frameOf(half));
  EXPECT_EQ(st.status, ServoStatus::scene_lost);
  EXPECT_NE(st.message.find("50%"), std::string::npos) << st.message;
  EXPECT_TRUE(st.velocity.isZero());
  EXPECT_DOUBLE_EQ(untexturedFraction(greyView(half)), 0.5);
}

TEST(Servo, AStartPastTheScenesEdgeRunsAndLeavingItsBestViewIsASceneLost) {
  std::vector<std::unique_ptr<ServoFeature>> one;
  one.push_back(std::make_unique<Scripted>(std::vector<double>{1.0}, std::vector<double>{1.0}));
  Servo servo(std::move(one), gaussNewton(), SwitchRule{});
  const cv::Mat scene = textured();
  servo.setDesired(frameOf(scene));
  const auto blackLeft = [&scene](int columns) {
    cv::Mat m = scene.clone();
    m(cv::Rect(0, 0, columns, 240)).setTo(0);
    return m;
  };
  // The run starts 40% past the edge, and goes on while it gets no worse
  // than 30% beyond its best view.
  EXPECT_EQ(servo.step(frameOf(blackLeft(128))).status, ServoStatus::running);
  EXPECT_EQ(servo.step(frameOf(blackLeft(160))).status, ServoStatus::running);  // 50%
  EXPECT_EQ(servo.step(frameOf(blackLeft(32))).status, ServoStatus::running);   // 10%, its best
  const ServoStep st = servo.step(frameOf(blackLeft(144)));                      // 45%
  EXPECT_EQ(st.status, ServoStatus::scene_lost);
  EXPECT_NE(st.message.find("45%"), std::string::npos) << st.message;
  EXPECT_NE(st.message.find("10% at best"), std::string::npos) << st.message;
}

TEST(Servo, AnErrorThatKeepsGrowingIsASceneLost) {
  std::vector<double> error;
  for (int i = 0; i < 40; ++i) error.push_back(i < 10 ? 1.0 - 0.05 * i : 0.55 * std::pow(1.1, i - 9));
  std::vector<std::unique_ptr<ServoFeature>> one;
  one.push_back(std::make_unique<Scripted>(error, std::vector<double>{1.0}));
  Servo servo(std::move(one), gaussNewton(), SwitchRule{});
  const cv::Mat scene = textured();
  servo.setDesired(frameOf(scene));
  ServoStep st;
  do st = servo.step(frameOf(scene));
  while (!st.finished());
  // The error falls to 0.55 (iteration 9), then rises from iteration 10:
  // 25 rises in a row at iteration 34, when it stands at 0.55 * 1.1^25.
  EXPECT_EQ(st.status, ServoStatus::scene_lost);
  EXPECT_EQ(st.iteration, 34);
  EXPECT_NE(st.message.find("rose"), std::string::npos) << st.message;
}

TEST(Servo, AnErrorThatRisesWhereTheWeightsLeaveItOutIsNoSceneLost) {
  // The recorded error rises as in the test above while the law's weighted
  // error falls (an occluder sliding in over windows that weigh nothing):
  // no scene lost ([scene-lost]); when the weighted one rises too, it is.
  std::vector<double> error, falling, rising;
  for (int i = 0; i < 40; ++i) {
    error.push_back(i < 10 ? 1.0 - 0.05 * i : 0.55 * std::pow(1.1, i - 9));
    falling.push_back(1.0 - 0.01 * i);
    rising.push_back(error.back());
  }
  for (const bool weights_rise : {false, true}) {
    std::vector<std::unique_ptr<ServoFeature>> one;
    one.push_back(std::make_unique<Scripted>(error, std::vector<double>{1.0}, weights_rise ? rising : falling));
    StopRules stop;
    stop.max_iterations = 40;
    Servo servo(std::move(one), gaussNewton(), SwitchRule{}, stop);
    const cv::Mat scene = textured();
    servo.setDesired(frameOf(scene));
    ServoStep st;
    do st = servo.step(frameOf(scene));
    while (!st.finished());
    if (weights_rise) {
      EXPECT_EQ(st.status, ServoStatus::scene_lost);
      EXPECT_EQ(st.iteration, 34);
    } else {
      EXPECT_EQ(st.status, ServoStatus::iteration_limit) << st.message;
    }
  }
}

TEST(Servo, AViewThatLeavesAFeatureUndefinedIsASceneLostNotAnException) {
  // The orientation stage on a uniform view: no window has a gradient.
  Method m;
  m.stages = {Stage{StageKind::orientation}};
  StopRules stop;
  stop.lost_untextured = 0;  // the rule that would see it first otherwise
  Servo servo(m, CameraParameters{}, 320, 240, stop);
  const cv::Mat desired = textured();
  servo.setDesired(frameOf(desired));
  const cv::Mat flat(240, 320, CV_8UC1, cv::Scalar(90));
  ServoStep s;
  ASSERT_NO_THROW(s = servo.step(frameOf(flat)));
  EXPECT_EQ(s.status, ServoStatus::scene_lost);
  EXPECT_TRUE(s.velocity.isZero());
  EXPECT_NE(s.message.find("no gradient in any orientation window"), std::string::npos) << s.message;
  // A desired frame it leaves undefined is still an error.
  try {
    servo.setDesired(frameOf(flat));
    ADD_FAILURE() << "a desired frame without gradient was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("no gradient"), std::string::npos) << e.what();
  }
}

TEST(Servo, OnePeriodsStepIsBoundedWhateverTheEquations) {
  // Normal equations that know almost nothing of the motion: H tiny, g not.
  class Blind : public ServoFeature {
   public:
    void setDesired(const Frame&) override {}
    NormalEquations evaluate(const Frame&) override {
      NormalEquations ne;
      ne.H = 1e-12 * Matrix6d::Identity();
      ne.g << 1, -2, 3, 0.5, -0.5, 1;
      ne.feature_error = 1;
      return ne;
    }
    std::string name() const override { return "blind"; }
  };
  StopRules stop;
  stop.lost_untextured = 0;
  std::vector<std::unique_ptr<ServoFeature>> stages;
  stages.push_back(std::make_unique<Blind>());
  Servo servo(std::move(stages), ControlOptions{}, SwitchRule{}, stop);
  const cv::Mat image = textured();
  servo.setDesired({greyView(image), {}, 0.8});
  const ServoStep s = servo.step({greyView(image), {}, 0.8});
  ASSERT_TRUE(s.velocity.allFinite());
  const double T = RobotModel{}.period_s, b = ControlOptions{}.max_step;
  EXPECT_LE(s.velocity.head<3>().norm() * T, b * 0.8 * (1 + 1e-12));
  EXPECT_LE(s.velocity.tail<3>().norm() * T, b * (1 + 1e-12));
  EXPECT_GT(std::max(s.velocity.head<3>().norm() * T / (b * 0.8), s.velocity.tail<3>().norm() * T / b), 0.999);
}

TEST(Servo, TheIterationLimitAndNonFiniteEquationsEndTheServo) {
  std::vector<std::unique_ptr<ServoFeature>> one;
  one.push_back(std::make_unique<Scripted>(std::vector<double>{1.0, 0.9, 0.8, 0.7}, std::vector<double>{1.0}));
  StopRules stop;
  stop.max_iterations = 3;
  Servo servo(std::move(one), gaussNewton(), SwitchRule{}, stop);
  const cv::Mat scene = textured();
  servo.setDesired(frameOf(scene));
  servo.step(frameOf(scene));
  servo.step(frameOf(scene));
  const ServoStep st = servo.step(frameOf(scene));
  EXPECT_EQ(st.status, ServoStatus::iteration_limit);
  EXPECT_NE(st.message.find("3"), std::string::npos);

  std::vector<std::unique_ptr<ServoFeature>> nan;
  nan.push_back(std::make_unique<Scripted>(std::vector<double>{std::nan("")}, std::vector<double>{1.0}));
  Servo broken(std::move(nan), gaussNewton(), SwitchRule{});
  broken.setDesired(frameOf(scene));
  EXPECT_EQ(broken.step(frameOf(scene)).status, ServoStatus::failed);
}

TEST(Servo, BadSetUpsGetASentence) {
  auto expectMessage = [](const std::function<void()>& f, const std::string& needle) {
    try {
      f();
      ADD_FAILURE() << "no exception; expected one naming " << needle;
    } catch (const InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  const CameraParameters camera;
  StopRules stop;
  stop.stall_ratio = 1.5;
  expectMessage([&] { Servo(method("kernel-photometric"), camera, 320, 240, stop); }, "stall_ratio");
  Method m = method("kernel-photometric");
  m.stages[1].get<PhotometricServoOptions>().border = -3;
  expectMessage([&] { Servo(m, camera, 320, 240); }, "stage 2");
  m.stages.clear();
  expectMessage([&] { Servo(m, camera, 320, 240); }, "no stage");
  expectMessage([&] { method("fastest"); }, "kernel-photometric");
  expectMessage([&] { Servo(std::vector<std::unique_ptr<ServoFeature>>{}, ControlOptions{}, SwitchRule{}); },
                "at least one stage");
  Servo servo(method("photometric"), camera, 320, 240);
  expectMessage([&] { servo.setDesired(Frame{}); }, "no image");
}

TEST(Methods, EveryNamedMethodIsAValidValueWithADescription) {
  for (const std::string& name : methodNames()) {
    const Method m = method(name);
    EXPECT_EQ(m.name, name);
    EXPECT_NO_THROW(m.validate()) << name;
    EXPECT_FALSE(methodDescription(name).empty());
    EXPECT_NO_THROW(Servo(m, CameraParameters{}, 320, 240)) << name;
  }
  EXPECT_EQ(method("coarse-to-fine").stageNames(), "blurred histogram+histogram+photometric");
  EXPECT_EQ(method("robust-normalized").stageNames(), "normalised histogram+normalised photometric");
  EXPECT_EQ(Method{}.name, kDefaultMethod);
  EXPECT_EQ(toJson(Method{}), toJson(method(kDefaultMethod)));
}

TEST(Names, EveryEnumHasOneSpellingThatParsesBack) {
  for (const std::string& n : names<ServoStatus>()) EXPECT_EQ(toString(parse<ServoStatus>(n)), n);
  for (const std::string& n : names<ControlLaw>()) EXPECT_EQ(toString(parse<ControlLaw>(n)), n);
  for (const std::string& n : names<WindowShape>()) EXPECT_EQ(toString(parse<WindowShape>(n)), n);
  for (const std::string& n : names<StageKind>()) EXPECT_EQ(toString(parse<StageKind>(n)), n);
  EXPECT_EQ(names<DepthMode>(), (std::vector<std::string>{"constant", "exact", "desired"}));
  try {
    parse<ControlLaw>("lm");
    ADD_FAILURE() << "parsed lm";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("gauss-newton, levenberg-marquardt"), std::string::npos) << e.what();
  }
}
