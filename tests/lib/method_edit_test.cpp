// A stage holds its own kind's options only (method.hpp's Stage), and the
// method edits behind histvs servo's options (editFeatures, setGradient, ...,
// keepOnly, setFinish, setCoarse, combineFirst) change what they say and
// nothing else, or refuse with a sentence.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "histvs/error.hpp"
#include "histvs/method.hpp"
#include "histvs/report.hpp"

namespace histvs {
namespace {

template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception";
  return {};
}

TEST(Stage, HoldsOneKindsOptionsAndFindsACombinedStagesParts) {
  const Stage z{StageKind::zncc};
  EXPECT_EQ(z.kind(), StageKind::zncc);
  EXPECT_TRUE(std::holds_alternative<ZnccServoOptions>(z.options));
  EXPECT_NE(z.find<ZnccServoOptions>(), nullptr);
  EXPECT_EQ(z.find<HistogramServoOptions>(), nullptr);
  EXPECT_EQ(z.featureKinds(), std::vector<StageKind>{StageKind::zncc});
  EXPECT_NE(refusal([&] { (void)z.get<PhotometricServoOptions>(); }).find("The zncc stage runs no photometric feature"),
            std::string::npos);

  // The default method's first stage stacks intensity and orientation histograms.
  Method m;
  Stage& first = m.stages[0];
  EXPECT_EQ(first.kind(), StageKind::combined);
  EXPECT_EQ(first.featureKinds(), (std::vector<StageKind>{StageKind::histogram, StageKind::orientation}));
  first.get<OrientationServoOptions>().bins = 20;
  EXPECT_EQ(std::get<OrientationServoOptions>(first.get<CombinedServoOptions>().features[1]).bins, 20);
  EXPECT_EQ(toJson(m)["stages"][0]["features"][1]["bins"], 20);
  EXPECT_EQ(first.find<ZnccServoOptions>(), nullptr);

  // Every kind's struct is its kind, and a stage built from options runs them.
  static_assert(kindOf<HistogramServoOptions>() == StageKind::histogram);
  static_assert(kindOf<MutualInformationServoOptions>() == StageKind::mutual_information);
  static_assert(kindOf<CombinedServoOptions>() == StageKind::combined);
  for (int k = 0; k < 6; ++k) {
    const auto kind = static_cast<StageKind>(k);
    EXPECT_EQ(kindOf(featureOptions(kind)), kind);
    EXPECT_EQ(Stage{kind}.kind(), kind);
    EXPECT_EQ(toJson(Stage{kind}), toJson(std::visit([](const auto& o) { return Stage{o}; }, featureOptions(kind))));
  }
}

TEST(MethodEdit, SharedOptionsReachEveryFeatureThatHasThem) {
  Method m = method("robust-histogram-orientation-zncc");
  setGradient(m, GradientFilter::sobel);
  setBorder(m, 12);
  setImplementation(m, Implementation::scalar);
  setInteraction(m, true);
  setThreads(m, 2);
  setRobust(m, false);
  setDepthMode(m, DepthMode::exact);
  setDepthEdgeRadius(m, 3);
  const nlohmann::json j = toJson(m);
  std::vector<nlohmann::json> features = {j["stages"][0]["features"][0], j["stages"][0]["features"][1],
                                          j["stages"][1]};
  for (const nlohmann::json& f : features) {
    EXPECT_EQ(f["gradient"], "sobel") << f.dump();
    EXPECT_EQ(f["border"], 12) << f.dump();
    EXPECT_EQ(f["implementation"], "scalar") << f.dump();
    EXPECT_EQ(f["interaction"], "desired") << f.dump();
    EXPECT_EQ(f["robust"], false) << f.dump();
    EXPECT_EQ(f["depth"], "exact") << f.dump();
    EXPECT_EQ(f["depth_edges"]["edge_radius"], 3) << f.dump();
    EXPECT_EQ(f["depth_edges"]["desired_edge_radius"], 3) << f.dump();
  }
  // Threads: the intensity histograms have them, orientation and zncc not.
  EXPECT_EQ(features[0]["threads"], 2);
  EXPECT_FALSE(features[1].contains("threads"));
  EXPECT_FALSE(features[2].contains("threads"));
  // The method as written: nothing else moved.
  Method expected = method("robust-histogram-orientation-zncc");
  EXPECT_EQ(j["control"], toJson(expected)["control"]);
  EXPECT_EQ(j["stages"][0]["control"], toJson(expected)["stages"][0]["control"]);
}

TEST(MethodEdit, OneKindsEditsRefuseAMethodWithoutThatKind) {
  Method m = method("kernel-photometric");
  editFeatures<HistogramServoOptions>(m, "Bins", [](HistogramServoOptions& h) { h.bins = 8; });
  EXPECT_EQ(m.stages[0].get<HistogramServoOptions>().bins, 8);
  const std::string e =
      refusal([&] { editFeatures<ZnccServoOptions>(m, "Option --zncc-tiles", [](ZnccServoOptions&) {}); });
  EXPECT_EQ(e, "Option --zncc-tiles sets the zncc stages; method kernel-photometric (histogram+photometric) has none.");
  Method o = method("orientation-zncc");
  EXPECT_NE(refusal([&] { editGrids(o, "Option --bins", [](HistogramGridOptions&) {}); })
                .find("sets the histogram and colour stages; method orientation-zncc"),
            std::string::npos);
  Method d;  // a combined stage's part is edited in place
  editGrids(d, "Option --bins", [](HistogramGridOptions& g) { g.bins = 32; });
  EXPECT_EQ(d.stages[0].get<HistogramServoOptions>().bins, 32);
}

TEST(MethodEdit, TheStagesEditsBuildWhatTheySay) {
  Method m = method("robust-histogram-orientation-zncc");
  setFinish(m, StageKind::photometric);
  // The last stage changes kind; the coarse ZNCC stage before it stays.
  ASSERT_EQ(m.stages.size(), 3u);
  EXPECT_EQ(m.stages[1].kind(), StageKind::zncc);
  EXPECT_EQ(m.stages[2].kind(), StageKind::photometric);
  // The stage keeps its law (mu 1e-4, half the gain) and takes the new kind's defaults.
  ASSERT_TRUE(m.stages[2].control);
  EXPECT_EQ(m.stages[2].control->mu, 1e-4);
  EXPECT_EQ(m.stages[2].control->lambda, 0.5 * m.control.lambda);
  EXPECT_FALSE(m.stages[2].get<PhotometricServoOptions>().robust);
  EXPECT_EQ(m.name, "custom");
  // none drops every finishing stage after the first.
  setFinish(m, std::nullopt);
  EXPECT_EQ(m.stageNames(), "light-tracked normalised combined histogram&orientation");
  setFinish(m, StageKind::zncc);
  EXPECT_EQ(toJson(m.stages[1]), toJson(finishingStage(StageKind::zncc)));
  EXPECT_NE(refusal([&] { setFinish(m, StageKind::histogram); }).find("photometric or zncc, got histogram"),
            std::string::npos);

  Method k = method("kernel-photometric");
  setCoarse(k, 2.5);
  EXPECT_EQ(k.stageNames(), "blurred histogram+histogram+photometric");
  setCoarse(k, 1.5);
  EXPECT_EQ(k.stages[0].preprocessing.blur_sigma, 1.5);
  setCoarse(k, 0);
  EXPECT_EQ(k.stageNames(), "histogram+photometric");
  EXPECT_NE(refusal([&] { setCoarse(k, -1); }).find("got -1"), std::string::npos);
  Method d;
  EXPECT_NE(refusal([&] { setCoarse(d, 2); }).find("starts with a combined stage"), std::string::npos);

  // combineFirst keeps the options of a kind the stage ran.
  Method p = method("kernel-photometric");
  p.stages[0].get<HistogramServoOptions>().bins = 24;
  combineFirst(p, {StageKind::histogram, StageKind::zncc});
  EXPECT_EQ(p.stages[0].featureKinds(), (std::vector<StageKind>{StageKind::histogram, StageKind::zncc}));
  EXPECT_EQ(p.stages[0].get<HistogramServoOptions>().bins, 24);
  EXPECT_EQ(toJson(p.stages[0].get<ZnccServoOptions>()), toJson(ZnccServoOptions{}));
  p.stages[0].get<CombinedServoOptions>().weighting = FeatureWeighting::none;
  combineFirst(p, {StageKind::zncc, StageKind::orientation});
  EXPECT_EQ(p.stages[0].get<CombinedServoOptions>().weighting, FeatureWeighting::none);
  EXPECT_EQ(p.stages[0].featureKinds(), (std::vector<StageKind>{StageKind::zncc, StageKind::orientation}));

  keepOnly(p, StageKind::photometric);
  EXPECT_EQ(p.stageNames(), "photometric");
  keepOnly(p, StageKind::mutual_information);
  EXPECT_EQ(toJson(p.stages[0]), toJson(Stage{StageKind::mutual_information}));
}

}  // namespace
}  // namespace histvs
