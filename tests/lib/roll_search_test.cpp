// The roll search's turned views (docs/derivation.md [roll-search]): a pixel
// turned by hand, and a turned view against the view of a camera rolled
// about its optical axis; the rule's bad values refused.
#include <gtest/gtest.h>

#include <cmath>

#include "histvs/error.hpp"
#include "histvs/servo.hpp"
#include "planar_view.hpp"
#include "roll_search.hpp"

namespace {

using namespace histvs;
using histvs::test::Image;

TEST(RollSearch, TurnsAPixelAboutThePrincipalPointByHand) {
  const CameraParameters camera{300, 300, 160, 120};
  Image image(320, 240, 0);
  image.fill(180 - 1, 120 - 1, 3, 3, 255);  // 20 px right of the principal point
  detail::RollDisc disc(camera, 320, 240);
  EXPECT_DOUBLE_EQ(disc.radius(), 117);
  // Unturned: the image itself inside the disc, mid-grey outside it.
  const GreyView same = disc.turned(image.view(), 0);
  EXPECT_EQ(same(180, 120), 255);
  EXPECT_EQ(same(160, 120), 0);
  EXPECT_EQ(same(5, 5), 128);
  // Turned by +90 deg: the pixel at x shows the image at R(-90 deg) x, so
  // what was 20 px right (x = (20, 0)) is now 20 px below: x = (0, 20).
  const GreyView t = disc.turned(image.view(), M_PI / 2);
  EXPECT_EQ(t(160, 140), 255);
  EXPECT_EQ(t(180, 120), 0);
  EXPECT_EQ(t(160, 100), 0);
  EXPECT_EQ(t(140, 120), 0);
}

TEST(RollSearch, TheViewTurnedByBIsWhatACameraTurnedByMinusBSees) {
  const test::View view = test::paperView(test::Texture::klimt);
  const Image desired = view.image();
  detail::RollDisc disc(view.camera, view.width, view.height);
  // Mean grey-level difference within the disc.
  const auto difference = [&](const GreyView& a, const Image& b) {
    double sum = 0;
    int n = 0;
    for (int v = 0; v < view.height; ++v)
      for (int u = 0; u < view.width; ++u)
        if (std::hypot(u - view.camera.u0, v - view.camera.v0) < disc.radius() - 1) {
          sum += std::abs(a(u, v) - b.at(v, u));
          ++n;
        }
    return sum / n;
  };
  for (const double b_deg : {40.0, -100.0}) {
    Vector6d roll;
    roll << 0, 0, 0, 0, 0, -b_deg * M_PI / 180;
    const GreyView turned = disc.turned(desired.view(), b_deg * M_PI / 180);
    // Both sample the texture, the turned view twice: a few grey levels.
    EXPECT_LT(difference(turned, view.image(expSE3(roll))), 4.0) << "turn by " << b_deg << " deg";
    // The camera turned the other way sees something else.
    EXPECT_GT(difference(turned, view.image(expSE3(-roll))), 20.0) << "turn by " << b_deg << " deg";
  }
}

TEST(RollSearch, BadValuesAreRefusedByName) {
  RollSearchRule r;
  r.validate();
  r.tries = -1;
  EXPECT_THROW(r.validate(), InvalidArgument);
  r = {};
  r.step_deg = 0.5;
  try {
    r.validate();
    FAIL() << "step_deg 0.5 accepted";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("step_deg"), std::string::npos) << e.what();
  }
  r = {};
  r.ratio = 1.5;
  EXPECT_THROW(r.validate(), InvalidArgument);
  r = {};
  r.sharpness = -0.1;
  EXPECT_THROW(r.validate(), InvalidArgument);
  StopRules s;
  s.roll_search.ratio = 0;
  EXPECT_THROW(s.validate(), InvalidArgument);
  // The principal point too near the border for a disc.
  EXPECT_THROW(detail::RollDisc(CameraParameters{300, 300, 5, 120}, 320, 240), InvalidArgument);
}

}  // namespace
