// The median and MAD of the robust weights (lib/src/robust_windows.hpp):
// the radix select on floats picks exactly the elements nth_element picks;
// and Tukey's constant sets where a window stops counting.
#include <gtest/gtest.h>

#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "robust_windows.hpp"

namespace {

using histvs::detail::medianAndMad;

void expectSameAsNthElement(const std::vector<float>& values) {
  std::vector<float> by_sorting;
  std::vector<std::uint32_t> keys;
  const auto a = medianAndMad(values, values.size(), by_sorting);  // the template: nth_element
  const auto b = medianAndMad(values, values.size(), keys);        // the radix select
  EXPECT_EQ(a.median, b.median) << values.size() << " values";
  EXPECT_EQ(a.mad, b.mad) << values.size() << " values";
}

}  // namespace

TEST(RobustScale, TheRadixSelectPicksWhatNthElementPicks) {
  std::mt19937 g(3);
  for (std::size_t n : {1u, 2u, 3u, 4u, 5u, 17u, 1000u, 76800u}) {
    std::vector<float> normal(n), grey(n), spiky(n);
    std::normal_distribution<float> noise(0.5f, 3.0f);
    std::uniform_int_distribution<int> level(-255, 255);
    for (std::size_t i = 0; i < n; ++i) {
      normal[i] = noise(g);
      grey[i] = static_cast<float>(level(g) / 4);  // many equal values, zeros among them
      spiky[i] = i % 7 == 0 ? 1e6f * noise(g) : 1e-6f * noise(g);  // far apart exponents
    }
    expectSameAsNthElement(normal);
    expectSameAsNthElement(grey);
    expectSameAsNthElement(spiky);
  }
  expectSameAsNthElement({-0.0f, 0.0f, -0.0f});
  expectSameAsNthElement({std::numeric_limits<float>::lowest(), std::numeric_limits<float>::max(), -1e-30f, 1e-30f});
  expectSameAsNthElement(std::vector<float>(1000, 42.0f));
}

// [robust-windows] by hand: 9 windows at distance 1 and 1.1 (median 1,
// MAD 0), the floor on the spread 0.1, one window at 1.3: r = 0.3 / (c 0.1).
// The default c = 4.685 keeps most of its weight, c = 4 less, and at
// c = 2.5 it weighs nothing.
TEST(RobustScale, TukeyConstantSetsWhereAWindowStopsCounting) {
  std::vector<double> distance = {1, 1, 1, 1, 1, 1, 1.1, 1.1, 1.1, 1.3};
  std::vector<double> scratch, weight;
  auto weightOfLast = [&](double c) {
    histvs::detail::tukeyWeights(distance, c, scratch, weight);
    return weight.back();
  };
  auto expected = [](double r) { return r < 1 ? (1 - r * r) * (1 - r * r) : 0.0; };
  EXPECT_NEAR(weightOfLast(4.685), expected(0.3 / (4.685 * 0.1)), 1e-6);
  EXPECT_NEAR(weightOfLast(4.0), expected(0.3 / 0.4), 1e-6);
  EXPECT_EQ(weightOfLast(2.5), 0.0);
  EXPECT_EQ(weight.front(), 1.0);  // at the median
  EXPECT_GT(weightOfLast(4.685), weightOfLast(4.0));
}
