// Light tracking (lib/src/light_tracker.hpp, docs/derivation.md
// [light-tracking]): a change of gain, offset and gradient between two
// frames is found on the cells that follow one law, with a shadow over part
// of the view and a fifth of the pixels clipped; the camera's own motion
// and a shadow alone are no change of light; the maps compose as functions.
#include "light_tracker.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace {

using histvs::detail::LightMap;
using histvs::detail::LightTracker;

constexpr int kW = 320, kH = 240;

// A painting-like texture: blocks of random grey over smooth waves, with
// detail in every 40 px cell; `shift` moves it left by that many pixels.
std::vector<double> texture(int shift) {
  std::mt19937 g(7);
  std::uniform_real_distribution<double> grey(-50, 50);
  std::vector<double> block(64 * 64);
  for (double& b : block) b = grey(g);
  std::vector<double> t(static_cast<std::size_t>(kW * kH));
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const int u = x + shift;
      t[static_cast<std::size_t>(y * kW + x)] = 165 + 35 * std::sin(u / 9.0) * std::cos(y / 13.0) +
                                                block[static_cast<std::size_t>((y / 12) * 64 + (u / 12) % 64)];
    }
  return t;
}

struct Light {
  double gain = 1, offset = 0, ramp = 0;  // ramp: grey levels from the left edge to the right one
  bool shadow = false;                    // a disc of 8% of the view at 0.3 of its light
};

std::vector<std::uint8_t> render(const std::vector<double>& t, const Light& l) {
  std::vector<std::uint8_t> image(t.size());
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      double v = t[static_cast<std::size_t>(y * kW + x)];
      const double dx = x - 200, dy = y - 120;
      if (l.shadow && dx * dx + dy * dy < 0.08 * kW * kH / M_PI) v *= 0.3;
      v = l.gain * v + l.offset + l.ramp * ((x + 0.5) / kW - 0.5);
      image[static_cast<std::size_t>(y * kW + x)] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    }
  return image;
}

double clippedFraction(const std::vector<std::uint8_t>& image) {
  return static_cast<double>(std::count(image.begin(), image.end(), std::uint8_t{255})) / image.size();
}

// The largest difference between two maps over the grey levels 20..200 and
// the whole image.
double largestDifference(const LightMap& a, const LightMap& b) {
  double worst = 0;
  for (double g : {20.0, 110.0, 200.0})
    for (double u : {-1.0, 0.0, 1.0})
      for (double v : {-1.0, 0.0, 1.0}) worst = std::max(worst, std::abs(a.at(g, u, v) - b.at(g, u, v)));
  return worst;
}

}  // namespace

TEST(LightTracker, FindsAChangeOfLightUnderAShadowAndClipping) {
  const std::vector<double> t = texture(0);
  const Light changed{1.3, -5, 40, true};
  const std::vector<std::uint8_t> before = render(t, {}), after = render(t, changed);
  ASSERT_GT(clippedFraction(after), 0.1) << "the test should clip a good part of the view";
  LightTracker tracker;
  tracker.observe(before.data(), kW, kH);
  EXPECT_FALSE(tracker.changed());
  tracker.observe(after.data(), kW, kH);
  ASSERT_TRUE(tracker.changed());
  // after = 1.3 before - 5 + 20 u, so before = (after + 5 - 20 u) / 1.3.
  const LightMap truth{1 / 1.3, 5 / 1.3, -20 / 1.3, 0};
  EXPECT_LT(largestDifference(tracker.map(), truth), 2.0) << tracker.map().gain << " " << tracker.map().offset << " "
                                                          << tracker.map().slope_u << " " << tracker.map().slope_v;
}

TEST(LightTracker, TheCamerasMotionAndAShadowAloneAreNoChangeOfLight) {
  LightTracker tracker;
  for (int shift = 0; shift <= 30; shift += 3) {
    const std::vector<std::uint8_t> frame = render(texture(shift), {1, 0, 0, shift >= 15});
    tracker.observe(frame.data(), kW, kH);
    EXPECT_FALSE(tracker.changed()) << "at a shift of " << shift << " px";
  }
  EXPECT_TRUE(tracker.map().identity());
}

TEST(LightTracker, ChangesComposeAndAResetForgetsThem) {
  const std::vector<double> t = texture(0);
  LightTracker tracker;
  for (const Light& l : {Light{}, Light{1.15, 5, 0, false}, Light{1.15 * 0.9, 5 * 0.9 - 12, 0, false}}) {
    const std::vector<std::uint8_t> frame = render(t, l);
    tracker.observe(frame.data(), kW, kH);
  }
  // The last frame is 1.035 g - 7.5 of the first.
  EXPECT_LT(largestDifference(tracker.map(), {1 / 1.035, 7.5 / 1.035, 0, 0}), 2.0);
  tracker.reset();
  EXPECT_FALSE(tracker.changed());
  EXPECT_FALSE(tracker.started());
  EXPECT_TRUE(tracker.map().identity());

  const LightMap first{1.1, -3, 2, -4}, then{0.8, 7, -1, 0.5};
  const LightMap both = then.after(first);
  for (double g : {0.0, 90.0, 255.0})
    for (double u : {-1.0, 0.3})
      for (double v : {-0.2, 1.0}) EXPECT_NEAR(both.at(g, u, v), then.at(first.at(g, u, v), u, v), 1e-9);
}

TEST(LightTracker, AFlatOrSaturatedFrameIsNoEvidence) {
  LightTracker tracker;
  const std::vector<std::uint8_t> flat(static_cast<std::size_t>(kW * kH), 255), textured = render(texture(0), {});
  tracker.observe(textured.data(), kW, kH);
  tracker.observe(flat.data(), kW, kH);
  EXPECT_FALSE(tracker.changed());
  tracker.observe(textured.data(), kW, kH);
  EXPECT_FALSE(tracker.changed());
}
