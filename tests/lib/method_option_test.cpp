// An option set by its place in the method's JSON (histvs::withOption, the
// CLI's --set): the option and nothing else changes, `*` reaches every stage
// and combined feature that has it, and a place or value that does not fit
// is a sentence naming it.
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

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
  EXPECT_EQ(b.stages[0].get<HistogramServoOptions>().border, 12);
  EXPECT_EQ(b.stages[1].get<PhotometricServoOptions>().border, 12);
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

namespace {

// The value at a place of a method's JSON.
const nlohmann::json& at(const nlohmann::json& j, const std::string& place) {
  const nlohmann::json* node = &j;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = place.find('.', start);
    const std::string part = place.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    node = node->is_array() ? &(*node)[std::stoul(part) - 1] : &(*node)[part];
    if (dot == std::string::npos) return *node;
    start = dot + 1;
  }
}

// Every leaf of the JSON under `node`, as its place ("stages.1.bins"); a
// pair ([7, 5]) is one leaf.
void leaves(const nlohmann::json& node, const std::string& place, std::vector<std::string>& out) {
  if (node.is_object()) {
    for (const auto& [k, v] : node.items()) leaves(v, place.empty() ? k : place + "." + k, out);
  } else if (node.is_array() && !node.empty() && node.front().is_object()) {
    for (std::size_t i = 0; i < node.size(); ++i) leaves(node[i], place + "." + std::to_string(i + 1), out);
  } else {
    out.push_back(place);
  }
}

// What toJson writes but no option sets: the method's and the stages' names,
// the kinds, a combined part's copy of its stage's preprocessing and law,
// and the switch rule's "or".
bool writtenOnly(const std::string& place) {
  const std::string last = place.substr(place.rfind('.') + 1);
  if (place == "name" || last == "name" || last == "or" || last == "kind" || last == "planes") return true;
  const auto f = place.find(".features.");
  if (f == std::string::npos) return false;
  const std::string rest = place.substr(place.find('.', f + 10) + 1);
  return rest == "blur_sigma_px" || rest == "normalize" || rest == "track_light" || rest.rfind("control.", 0) == 0;
}

}  // namespace

TEST(MethodOption, EveryOptionOfEveryMethodIsDescribedAndSetsBackToItself) {
  for (const std::string& name : methodNames()) {
    Method m = method(name);
    m.stages.front().control = ControlOptions{};  // a stage's own law is described too
    m.control.adaptive_mu = true;                  // and the adaptive damping's bounds
    const nlohmann::json j = toJson(m);
    std::vector<std::string> expected;
    leaves(j, "", expected);
    std::set<std::string> settable;
    for (const std::string& p : expected)
      if (!writtenOnly(p)) settable.insert(p);

    std::set<std::string> described;
    for (const OptionHelp& o : describeOptions(m)) {
      SCOPED_TRACE(name + ": " + o.place);
      EXPECT_GT(o.help.size(), 10u);
      EXPECT_EQ(o.value, at(j, o.place).dump());
      if (writtenOnly(o.place)) continue;
      described.insert(o.place);
      // Setting an option to the value it has gives the same method.
      EXPECT_EQ(toJson(withOption(m, o.place, o.value)), j);
    }
    EXPECT_EQ(described, settable) << name;
  }
}
