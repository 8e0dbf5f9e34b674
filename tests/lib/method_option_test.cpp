// An option set by its place in the method's JSON (histvs::withOption, the
// CLI's --set): the option and nothing else changes, `*` reaches every stage
// and combined feature that has it, and a place or value that does not fit
// is a sentence naming it.
#include <gtest/gtest.h>

#include <string>

#include "histvs/error.hpp"
#include "histvs/method_file.hpp"
#include "histvs/report.hpp"

using namespace histvs;

namespace {

std::string refusal(const Method& m, const std::string& place, const std::string& value) {
  try {
    withOption(m, place, value);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST(MethodOption, SetsTheOptionAtItsPlaceAndNothingElse) {
  const Method m = method("robust-histogram-orientation-zncc");
  const Method e = withOption(m, "stages.2.tiles", "[6, 4]");
  EXPECT_EQ(e.stages[1].get<ZnccServoOptions>().tiles_x, 6);
  EXPECT_EQ(e.stages[1].get<ZnccServoOptions>().tiles_y, 4);
  Method expected = m;
  expected.stages[1].get<ZnccServoOptions>().tiles_x = 6;
  expected.stages[1].get<ZnccServoOptions>().tiles_y = 4;
  EXPECT_EQ(toJson(e), toJson(expected));
  EXPECT_EQ(withOption(m, "stages.1.features.2.bins", "10").stages[0].get<OrientationServoOptions>().bins, 10);
  EXPECT_EQ(withOption(m, "stages.2.gradient", "sobel").stages[1].get<ZnccServoOptions>().gradient, GradientFilter::sobel);
  EXPECT_EQ(withOption(m, "control.lambda", "9").control.lambda, 9.0);
  EXPECT_EQ(withOption(m, "switch.patience", "8").switch_rule.patience, 8);
}

TEST(MethodOption, AStarReachesEveryStageAndCombinedFeatureThatHasTheOption) {
  const Method e = withOption(method("robust-histogram-orientation-zncc"), "stages.*.robust", "false");
  EXPECT_FALSE(e.stages[0].get<HistogramServoOptions>().robust);
  EXPECT_FALSE(e.stages[0].get<OrientationServoOptions>().robust);
  EXPECT_FALSE(e.stages[1].get<ZnccServoOptions>().robust);
  const Method b = withOption(method("kernel-photometric"), "stages.*.border", "12");
  EXPECT_EQ(b.stages[0].get<HistogramServoOptions>().grid.border, 12);
  EXPECT_EQ(b.stages[1].get<PhotometricServoOptions>().photometric.border, 12);
}

TEST(MethodOption, BadPlacesAndValuesAreSentencesNamingThem) {
  const Method m = method("robust");
  EXPECT_NE(refusal(m, "stages.3.bins", "4").find("stages has 2 entries"), std::string::npos);
  EXPECT_NE(refusal(m, "stages.0.bins", "4").find("counted from 1"), std::string::npos);
  EXPECT_NE(refusal(m, "stages.1.binz", "4").find("the options there: bins"), std::string::npos);
  EXPECT_NE(refusal(m, "stages.1.name", "x").find("written from the method's other options"), std::string::npos);
  EXPECT_NE(refusal(m, "stages.*.frobnicate", "1").find("'frobnicate'"), std::string::npos);
  EXPECT_NE(refusal(m, "stages.1.bins", "1").find("stage 1 (histogram)"), std::string::npos);
  EXPECT_NE(refusal(m, "stages.1.gradient", "fast").find("fast"), std::string::npos);
  EXPECT_NE(refusal(m, "", "1").find("must not be empty"), std::string::npos);
  for (const char* whole : {"stages.*", "stages.1", "stages", "control"})
    EXPECT_NE(refusal(m, whole, "1").find("give one of"), std::string::npos) << whole;
  EXPECT_NE(refusal(m, "stages.1.features.1.bins", "1").find("No option is at"), std::string::npos);
  EXPECT_NE(refusal(m, "stages.1.grid", std::string(100000, '[')).find("a short list"), std::string::npos);
  EXPECT_NE(refusal(method("robust-histogram-orientation-zncc"), "stages.1.features.1.normalize", "true")
                .find("cannot be set itself"),
            std::string::npos);
}
