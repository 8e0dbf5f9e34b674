// Robustness machinery: the perturbations are what they say and repeat for
// a seed; the preprocessing matches OpenCV's filter and undoes a global
// exposure change; robust weights and normalisation are what make the
// occluded and relit runs converge, judged against the true pose error.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "histvs/error.hpp"
#include "histvs/method.hpp"
#include "histvs/opencv_interop.hpp"
#include "histvs/preprocessed_servo_feature.hpp"
#include "histvs_kernels/gaussian_blur.hpp"
#include "histvs_sim/plant/conditions.hpp"
#include "histvs_sim/plant/perturbation.hpp"
#include "histvs_sim/render/texture.hpp"
#include "histvs_sim/scenarios/scenario_run.hpp"

using namespace histvs;

namespace {

cv::Mat flat(int grey) { return cv::Mat(240, 320, CV_8UC1, cv::Scalar(grey)); }

// A stage that records what it was given and reports a fixed error.
class Probe : public ServoFeature {
 public:
  explicit Probe(std::string name) : name_(std::move(name)) {}
  void setDesired(const Frame& f) override { desired_mean = cv::mean(toMat(f.image))[0]; }
  NormalEquations evaluate(const Frame& f) override {
    ++evaluations;
    current_mean = cv::mean(toMat(f.image))[0];
    left_mean = cv::mean(toMat(f.image)(cv::Rect(0, 0, 160, 240)))[0];
    NormalEquations ne;
    ne.feature_error = 1;
    return ne;
  }
  std::string name() const override { return name_; }
  static cv::Mat toMat(const GreyView& v) {
    return cv::Mat(v.height, v.width, CV_8UC1, const_cast<std::uint8_t*>(v.data), static_cast<std::size_t>(v.stride));
  }
  int evaluations = 0;
  double desired_mean = -1, current_mean = -1, left_mean = -1;

 private:
  std::string name_;
};

ServoSummary run(const sim::Scenario& s) { return sim::runScenario(s).summary; }

bool success(const ServoSummary& r) { return r.final_error.translation_m < 1e-3 && r.final_error.rotation_deg < 0.1; }

}  // namespace

TEST(Perturbation, NoiseHasItsSigmaAndRepeatsForASeed) {
  sim::Perturbations p;
  p.noise.sigma = 4;
  cv::Mat a = flat(128), b = flat(128), c = flat(128), face;
  sim::applyPerturbations(p, 7, a, face);
  sim::applyPerturbations(p, 7, b, face);
  sim::applyPerturbations(p, 8, c, face);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0);
  cv::Scalar mean, stddev;
  cv::meanStdDev(a, mean, stddev);
  EXPECT_NEAR(mean[0], 128, 0.1);
  // Rounding to grey levels adds 1/12 to the variance.
  EXPECT_NEAR(stddev[0], std::sqrt(16 + 1.0 / 12), 0.1);
}

TEST(Perturbation, LightingIsTheAffineMapWithItsRampFromItsIteration) {
  sim::Perturbations p;
  p.lighting = {1.5, -20, 40, 10};
  cv::Mat before = flat(100), after = flat(100), face;
  sim::applyPerturbations(p, 9, before, face);
  sim::applyPerturbations(p, 10, after, face);
  EXPECT_EQ(cv::countNonZero(before != 100), 0);
  EXPECT_EQ(after.at<std::uint8_t>(120, 0), 110);    // 150 - 20 - 20
  EXPECT_EQ(after.at<std::uint8_t>(120, 319), 150);  // 150 - 20 + 20
  cv::Mat bright = flat(250);
  sim::applyPerturbations(p, 10, bright, face);
  EXPECT_EQ(bright.at<std::uint8_t>(0, 319), 255);  // clamped, not wrapped
}

TEST(Perturbation, OccluderCoversItsAreaSlidesAndStays) {
  sim::Occluder o = sim::paperOccluder();
  EXPECT_TRUE(sim::occluderRect(o, 9, 320, 240).empty());
  const cv::Rect first = sim::occluderRect(o, 10, 320, 240), whole = sim::occluderRect(o, 31, 320, 240);
  EXPECT_LT(first.area(), whole.area());
  EXPECT_NEAR(whole.area() / (320.0 * 240), 0.15, 0.005);
  EXPECT_EQ(sim::occluderRect(o, 500, 320, 240), whole);
  // The textured face moves with the occluder: the column that is the
  // face's left edge at iteration 31 is the one 6 px further right at 30.
  sim::Perturbations p;
  p.occluder = o;
  cv::Mat at30 = flat(0), at31 = flat(0), face;
  sim::applyPerturbations(p, 30, at30, face);
  sim::applyPerturbations(p, 31, at31, face);
  const cv::Rect r30 = sim::occluderRect(o, 30, 320, 240);
  EXPECT_EQ(r30.x, whole.x + 6);
  EXPECT_EQ(cv::norm(at31(cv::Rect(whole.x, whole.y, r30.width, whole.height)),
                     at30(cv::Rect(r30.x, r30.y, r30.width, r30.height)), cv::NORM_INF),
            0);
  o.area_fraction = 1.5;
  EXPECT_THROW(o.validate(), InvalidArgument);
}

TEST(Preprocessing, GaussianBlurMatchesOpenCV) {
  const cv::Mat t = sim::proceduralTexture(97, 61, 3);
  for (double sigma : {0.7, 2.0, 3.0}) {
    const std::vector<float> taps = kernels::gaussianTaps(sigma);
    std::vector<float> scratch(static_cast<std::size_t>(t.total()));
    cv::Mat ours(t.size(), CV_8UC1), theirs;
    kernels::gaussianBlur(toKernel(greyView(t)), taps, scratch.data(), ours.data, ours.cols);
    const int k = static_cast<int>(taps.size());
    cv::GaussianBlur(t, theirs, cv::Size(k, k), sigma, sigma, cv::BORDER_REPLICATE);
    EXPECT_LE(cv::norm(ours, theirs, cv::NORM_INF), 1) << sigma;
  }
}

TEST(Preprocessing, NormalisationUndoesAGlobalExposureChange) {
  const cv::Mat t = sim::proceduralTexture(320, 240, 5);
  cv::Mat relit;
  t.convertTo(relit, CV_8UC1, 1.3, -25);
  auto probe = std::make_unique<Probe>("probe");
  Probe* seen = probe.get();
  PreprocessedServoFeature f(std::move(probe), {0, true}, 320, 240);
  f.setDesired({greyView(t), {}, 1});
  f.evaluate({greyView(relit), {}, 1});
  EXPECT_NEAR(seen->current_mean, seen->desired_mean, 1.5);
  EXPECT_THROW(PreprocessedServoFeature(std::make_unique<Probe>("p"), {25, false}, 320, 240), InvalidArgument);
}

TEST(Preprocessing, LightTrackingKeepsTheFirstFramesNormalisationThroughAShadow) {
  // The first frame sets the percentiles; a shadow over a tenth of the next
  // moves its 5th percentile, which plain normalisation follows and light
  // tracking does not: what is not shadowed keeps its grey levels.
  const cv::Mat t = sim::proceduralTexture(320, 240, 5);
  cv::Mat shadowed = t.clone();
  shadowed(cv::Rect(200, 60, 96, 80)) *= 0.3;
  for (bool track : {false, true}) {
    auto probe = std::make_unique<Probe>("probe");
    Probe* seen = probe.get();
    Preprocessing pre;
    pre.normalize = true;
    pre.track_light = track;
    PreprocessedServoFeature f(std::move(probe), pre, 320, 240);
    EXPECT_EQ(f.name(), track ? "light-tracked normalised probe" : "normalised probe");
    f.setDesired({greyView(t), {}, 1});
    f.evaluate({greyView(t), {}, 1});
    const double before = seen->left_mean;
    f.evaluate({greyView(shadowed), {}, 1});
    if (track)
      EXPECT_NEAR(seen->left_mean, before, 0.5);
    else
      EXPECT_GT(std::abs(seen->left_mean - before), 3);
  }
  Preprocessing bad;
  bad.track_light = true;
  try {
    PreprocessedServoFeature(std::make_unique<Probe>("p"), bad, 320, 240);
    ADD_FAILURE() << "light tracking without the normalisation was accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("track_light true, normalize false"), std::string::npos) << e.what();
  }
}

TEST(RobustServo, OcclusionNeedsTheRobustWeightsAndConvergesWithThem) {
  sim::Scenario s = sim::scenario("paper-occlusion");
  const ServoSummary robust = run(s);
  std::printf("  paper-occlusion robust: %s\n", robust.briefReport().c_str());
  EXPECT_TRUE(success(robust));
  EXPECT_TRUE(robust.success);
  s.method = method("kernel-photometric");
  const ServoSummary plain = run(s);
  std::printf("  paper-occlusion without robust weights: %s\n", plain.briefReport().c_str());
  EXPECT_FALSE(success(plain));
}

TEST(RobustServo, NormalisationUndoesAnExposureChangeInTheLoop) {
  sim::Scenario s = sim::scenario("paper-6dof");
  s.perturb.lighting = {1.25, -15, 0, 10};
  const ServoSummary plain = run(s);
  for (Stage& st : s.method.stages) st.preprocessing.normalize = true;
  const ServoSummary normalised = run(s);
  std::printf("  exposure change: plain %s | normalised %s\n", plain.briefReport().c_str(),
              normalised.briefReport().c_str());
  EXPECT_FALSE(success(plain));
  EXPECT_TRUE(success(normalised));
}

TEST(RobustServo, LightTrackingHoldsAShadowThatComesWithAnExposureChange) {
  // From 15 mm / 1.7 deg, a frame late within vpRobot's limits: at
  // iteration 10 the exposure changes and a shadow falls on the view. With
  // the percentiles of each frame the first stage runs 26 cm away
  // (docs/robustness.md); with the light tracked it converges.
  sim::Scenario s = sim::scenario("paper-6dof");
  sim::applyCondition(s, "exposure+shadow");
  const double degree = M_PI / 180;
  s.init << 0.01, 0.01, 0.005, degree, degree, degree;
  s.robot.robot.delay_frames = 1;
  s.robot.robot.limits = VelocityLimits::visp();
  s.method = method("robust-histogram-orientation-zncc");
  ASSERT_TRUE(s.method.stages[0].preprocessing.track_light);
  const ServoSummary tracked = run(s);
  s.method.stages[0].preprocessing.track_light = false;
  const ServoSummary plain = run(s);
  std::printf("  exposure+shadow: tracked %s | percentiles per frame %s\n", tracked.briefReport().c_str(),
              plain.briefReport().c_str());
  EXPECT_TRUE(success(tracked));
  EXPECT_GT(plain.final_error.translation_m, 0.05);
}

TEST(RobustServo, TheCoarseZnccStageClosesWhatACastShadowLeaves) {
  // A draw of paper-6dof's 10 cm / 10 deg (seed 2), a frame late within
  // vpRobot's limits: the shadow holds the stacked first stage 6 cm off the
  // goal, beyond the fine ZNCC finish's basin; the coarse ZNCC stage brings
  // the camera within a millimetre, and the fine one converges
  // (docs/robustness.md).
  sim::Scenario s = sim::scenario("paper-6dof");
  sim::applyCondition(s, "shadow");
  const double degree = M_PI / 180;
  s.init << -0.0686695378, 0.0435396384, -0.00231754971, -6.52895989 * degree, 0.158992789 * degree,
      1.25189952 * degree;
  s.robot.robot.delay_frames = 1;
  s.robot.robot.limits = VelocityLimits::visp();
  s.method = method("robust-histogram-orientation-zncc");
  ASSERT_EQ(s.method.stages.size(), 3u);
  const ServoSummary r = run(s);
  std::printf("  shadow, seed 2 draw 6: %s\n", r.briefReport().c_str());
  EXPECT_TRUE(success(r));
  const auto entering = [&](int stage) {
    return std::find_if(r.records.begin(), r.records.end(), [&](const IterationRecord& x) { return x.stage == stage; });
  };
  ASSERT_NE(entering(1), r.records.end());
  ASSERT_NE(entering(2), r.records.end());
  EXPECT_GT(entering(1)->translation_error_m, 0.04);
  EXPECT_LT(entering(2)->translation_error_m, 0.001);
}

TEST(RobustServo, AnOccluderSlidingInIsNoSceneLostForRobustWindows) {
  // A draw of seed 3 (10 cm / 10 deg, a frame late within vpRobot's
  // limits) under occlusion and a shadow: the occluder raises the recorded
  // error for 21 frames while the first stage closes from 6 to 4 cm; the
  // weighted error does not rise with it, so the run goes on and converges
  // (derivation.md [scene-lost]).
  sim::Scenario s = sim::scenario("paper-6dof");
  sim::applyCondition(s, "occlusion+shadow");
  const double degree = M_PI / 180;
  s.init << 0.019500489, -0.0795449519, 0.0183999754, 1.33789886 * degree, -0.543400759 * degree,
      -0.331310961 * degree;
  s.robot.robot.delay_frames = 1;
  s.robot.robot.limits = VelocityLimits::visp();
  s.method = method("robust-histogram-orientation-zncc");
  const ServoSummary r = run(s);
  std::printf("  occlusion+shadow, seed 3 draw 0: %s\n", r.briefReport().c_str());
  EXPECT_NE(r.termination, ServoStatus::scene_lost);
  EXPECT_TRUE(success(r));
}

TEST(RobustServo, CoarseToFineSwitchesTwiceAndConverges) {
  sim::Scenario s = sim::scenario("paper-6dof");
  s.method = method("coarse-to-fine");
  const sim::ScenarioRun r = sim::runScenario(s);
  std::printf("  coarse-to-fine: %s, switches %s\n", r.summary.briefReport().c_str(),
              r.servo["switch_iterations"].dump().c_str());
  EXPECT_TRUE(success(r.summary));
  const std::vector<int>& sw = r.summary.switch_iterations;
  ASSERT_EQ(sw.size(), 2u);
  EXPECT_GT(sw[0], 0);
  EXPECT_GT(sw[1], sw[0]);
}
