// Combined conditions (histvs_sim/plant/conditions.hpp) from the command line:
// histvs servo applies them in order, and a study refuses one listed twice
// in two spellings.
#include <gtest/gtest.h>

#include <string>

#include "shell_support.hpp"

TEST(Conditions, TheServoAndTheStudyTakeCombinations) {
  const auto servo = histvs::test::shellOutput(std::string(HISTVS_CLI) +
                                               " servo --dry-run --condition lighting+occlusion --light-ramp 20");
  ASSERT_EQ(servo.code, 0) << servo.output;
  EXPECT_NE(servo.output.find("\"area_fraction\": 0.15"), std::string::npos) << servo.output;
  EXPECT_NE(servo.output.find("\"ramp\": 20.0"), std::string::npos) << servo.output;  // adjusted after it
  EXPECT_NE(servo.output.find("\"gain\": 1.2"), std::string::npos) << servo.output;
  const auto bad = histvs::test::shellOutput(std::string(HISTVS_CLI) + " servo --dry-run --condition exposure+lighting");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("which both set the lighting"), std::string::npos) << bad.output;
  const auto twice = histvs::test::shellOutput(std::string(HISTVS_CLI) +
                                               " study compare --dry-run --conditions occlusion+noise,noise+occlusion");
  EXPECT_EQ(twice.code, 2) << twice.output;
  EXPECT_NE(twice.output.find("lists 'occlusion+noise' twice"), std::string::npos) << twice.output;
}
