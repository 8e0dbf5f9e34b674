// The combined stage (docs/derivation.md [combined-stage]): the parts'
// normal equations summed with their weights, the desired-trace weights
// giving every part the same curvature at the goal, a combined method that
// converges by the true pose error, and bad stacks refused with a sentence.
#include <gtest/gtest.h>

#include <cstdio>

#include "histvs/combined_servo_feature.hpp"
#include "histvs/error.hpp"
#include "histvs/method.hpp"
#include "histvs_sim/scenarios/scenario_run.hpp"
#include "test_scenes.hpp"

using namespace histvs;

namespace {

template <class F>
void expectMessage(F&& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning '" << needle << "'";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

Stage histogramAndOrientation(FeatureWeighting w) {
  return Stage{CombinedServoOptions{{HistogramServoOptions{}, OrientationServoOptions{}}, w}};
}

}  // namespace

TEST(Combined, SumsItsPartsWithTheirWeights) {
  const test::SimView view = test::simPaperView(test::Texture::klimt);
  const cv::Mat desired = view.image();
  Vector6d off;
  off << 0.01, -0.005, 0.01, 0.01, -0.01, 0.02;
  const cv::Mat current = view.image(poseFromVector(off));
  const Frame d{greyView(desired), {}, 0.8}, c{greyView(current), {}, 0.8};
  NormalEquations parts[2];
  double trace_at_goal[2];
  for (int i = 0; i < 2; ++i) {
    Stage st{i == 0 ? StageKind::histogram : StageKind::orientation};
    auto f = makeFeature(st, view.camera, 320, 240);
    f->setDesired(d);
    trace_at_goal[i] = f->evaluate(d).H.trace();
    parts[i] = f->evaluate(c);
  }
  for (FeatureWeighting w : {FeatureWeighting::none, FeatureWeighting::residual_count, FeatureWeighting::desired_trace}) {
    auto f = makeFeature(histogramAndOrientation(w), view.camera, 320, 240);
    f->setDesired(d);
    const NormalEquations ne = f->evaluate(c);
    const auto& weights = dynamic_cast<CombinedServoFeature&>(*f).weights();
    for (int i = 0; i < 2; ++i) {
      const double expected = w == FeatureWeighting::none             ? 1.0
                              : w == FeatureWeighting::residual_count ? 1.0 / parts[i].count
                                                                      : 1.0 / trace_at_goal[i];
      EXPECT_NEAR(weights[i], expected, 1e-12 * expected) << toString(w);
    }
    const Matrix6d H = weights[0] * parts[0].H + weights[1] * parts[1].H;
    EXPECT_LT((ne.H - H).norm(), 1e-9 * H.norm()) << toString(w);
    EXPECT_EQ(ne.count, parts[0].count + parts[1].count);
    EXPECT_EQ(f->name(), "histogram+orientation");
  }
  EXPECT_EQ(histogramAndOrientation(FeatureWeighting::none).name(), "combined histogram&orientation");
}

TEST(Combined, TheCombinedMethodsConverge) {
  for (const char* name : {"histogram-orientation-photometric", "chromaticity-orientation-zncc"}) {
    sim::Scenario s = sim::scenario("paper-4dof");
    s.scene.colour = true;
    s.method = method(name);
    const sim::ScenarioRun run = sim::runScenario(s);
    std::printf("  paper-4dof in colour, %s: %s\n", name, run.summary.briefReport().c_str());
    EXPECT_TRUE(run.summary.success) << name;
    EXPECT_LT(run.summary.final_error.translation_m, 1e-3) << name;
    EXPECT_LT(run.summary.final_error.rotation_deg, 0.1) << name;
  }
}

TEST(Combined, BadStacksGetASentence) {
  Stage s{StageKind::combined};
  auto& parts = s.get<CombinedServoOptions>().features;
  parts = {HistogramServoOptions{}};
  expectMessage([&] { s.validate(); }, "two or more features, got 1");
  parts = {HistogramServoOptions{}, HistogramServoOptions{}};
  expectMessage([&] { s.validate(); }, "'histogram' appears twice");
  expectMessage([] { (void)featureOptions(StageKind::combined); }, "cannot contain another combined stage");
  Method m;
  expectMessage([&] { combineFirst(m, {StageKind::histogram, StageKind::combined}); },
                "cannot contain another combined stage");
  parts = {HistogramServoOptions{}, OrientationServoOptions{}};
  s.get<OrientationServoOptions>().bins = 2;
  expectMessage([&] { s.validate(); }, "Its orientation feature: Orientation bins must be in 4..64, got 2");
  expectMessage([] { (void)parse<FeatureWeighting>("equal"); }, "desired-trace");
}
