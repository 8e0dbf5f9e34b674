// Look-at draws (docs/basin.md): inside their box, the principal point on
// the look-at point, the roll about the optical axis, the rows of a study
// that records them, and the options that do not fit them refused.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "histvs/error.hpp"
#include "histvs_sim/render/planar_renderer.hpp"
#include "histvs_sim/render/texture.hpp"
#include "histvs_sim/studies/compare_study.hpp"
#include "histvs_sim/studies/study_runner.hpp"

namespace {

using histvs::Pose;
using histvs::Vector6d;
using histvs::sim::drawLookAt;
using histvs::sim::lookAtOffset;

constexpr double kD = 0.6;

// The initial cMo of a draw: the scene's frame in the initial camera's.
Pose initialCMo(const histvs::sim::LookAtDraw& a, double d) {
  Pose cdMo = Pose::Identity();
  cdMo.translation() = Eigen::Vector3d(0, 0, d);
  return histvs::poseFromVector(lookAtOffset(a, d)).inverse() * cdMo;
}

}  // namespace

TEST(LookAtDraws, StayInsideTheirBoxAndAreDeterministic) {
  for (int i = 0; i < 500; ++i) {
    const auto a = drawLookAt(5, i, kD, 1.0, 90), b = drawLookAt(5, i, kD, 1.0, 90);
    EXPECT_EQ(a.position_m, b.position_m);
    EXPECT_LE(std::abs(a.position_m.x()), kD);
    EXPECT_LE(std::abs(a.position_m.y()), kD);
    EXPECT_LE(std::abs(a.position_m.z() + kD), kD / 4);
    EXPECT_GE(a.look_at_m.norm(), 0.13 * kD - 1e-12);
    EXPECT_LE(a.look_at_m.norm(), 0.53 * kD + 1e-12);
    EXPECT_LE(std::abs(a.roll_deg), 90);
    // A scale of 0.5 halves the box and the radius.
    const auto h = drawLookAt(5, i, kD, 0.5, 90);
    EXPECT_LE(std::abs(h.position_m.x()), kD / 2);
    EXPECT_LE(h.look_at_m.norm(), 0.53 * kD / 2 + 1e-12);
  }
  EXPECT_NE(drawLookAt(5, 0, kD, 1.0, 0).position_m, drawLookAt(6, 0, kD, 1.0, 0).position_m);
  EXPECT_EQ(drawLookAt(5, 3, kD, 1.0, 0).roll_deg, 0);
}

TEST(LookAtDraws, ThePrincipalPointSeesTheLookAtPointAndTheRollTurnsAboutIt) {
  for (int i = 0; i < 50; ++i) {
    const auto a = drawLookAt(2, i, kD, 1.0, 180);
    const Pose cMo = initialCMo(a, kD);
    const Eigen::Vector3d p = cMo * Eigen::Vector3d(a.look_at_m.x(), a.look_at_m.y(), 0);
    EXPECT_GT(p.z(), 0);
    EXPECT_NEAR(p.x() / p.z(), 0, 1e-12);
    EXPECT_NEAR(p.y() / p.z(), 0, 1e-12);
    // The camera centre is where the draw put it.
    EXPECT_TRUE(cMo.inverse().translation().isApprox(a.position_m, 1e-12));
    // Unrolled, the camera is the desired one turned by the shortest
    // rotation onto its axis; the roll is the angle between the two x axes.
    auto unrolled = a;
    unrolled.roll_deg = 0;
    const Eigen::Matrix3d oRc = cMo.linear().transpose(), oRc0 = initialCMo(unrolled, kD).linear().transpose();
    EXPECT_NEAR(std::acos(std::clamp(oRc.col(0).dot(oRc0.col(0)), -1.0, 1.0)) * 180 / M_PI, std::abs(a.roll_deg), 1e-6);
    EXPECT_NEAR(oRc.col(2).dot(oRc0.col(2)), 1, 1e-12);
    // The shortest rotation turns about an axis in the desired image plane.
    const Eigen::AngleAxisd turn(oRc0);
    EXPECT_NEAR(turn.axis().z() * turn.angle(), 0, 1e-9);
  }
}

TEST(LookAtDraws, TheRenderedViewIsCentredOnTheLookAtPoint) {
  // A 2 x 1.5 m plane whose left half is dark, right half bright: the
  // principal point's pixel has the grey level of the side the draw looks at.
  cv::Mat tex(150, 200, CV_8U, cv::Scalar(40));
  tex.colRange(100, 200).setTo(220);
  histvs::sim::PlanarRenderer renderer(histvs::sim::PlanarScene{tex, 2.0, 1.5});
  histvs::sim::Rendering view;
  int checked = 0;
  for (int i = 0; i < 40 && checked < 10; ++i) {
    const auto a = drawLookAt(9, i, kD, 1.0, 30);
    if (std::abs(a.look_at_m.x()) < 0.05) continue;  // too close to the seam for a 3 x 3 patch
    renderer.render(initialCMo(a, kD), {386, 386, 160, 120}, 320, 240, view);
    const int expected = a.look_at_m.x() < 0 ? 40 : 220;
    EXPECT_NEAR(view.image.at<unsigned char>(120, 160), expected, 2) << "draw " << i;
    ++checked;
  }
  EXPECT_EQ(checked, 10);
}

TEST(LookAtDraws, TheStudyValidatesItsOptions) {
  histvs::sim::CompareOptions o;
  o.scenario = "look-at-plane";
  o.methods = {"photometric"};
  o.draws_kind = "look-at";
  o.max_roll_deg = 180;
  EXPECT_NO_THROW(o.validate());
  o.max_roll_deg = 181;
  EXPECT_THROW(o.validate(), histvs::InvalidArgument);
  o.max_roll_deg = 30;
  o.scales = {4.0};  // the box's depth would reach the scene
  EXPECT_THROW(o.validate(), histvs::InvalidArgument);
  o.scales = {1.0};
  o.offset_frame = "object";
  EXPECT_THROW(o.validate(), histvs::InvalidArgument);
  o.offset_frame = "camera";
  o.draws_kind = "ball";  // a roll bound for ball draws would be ignored
  EXPECT_THROW(o.validate(), histvs::InvalidArgument);
  o.draws_kind = "grid";
  EXPECT_THROW(o.validate(), histvs::InvalidArgument);
  // study.json keeps them; one written before look-at draws drew in a ball.
  o.draws_kind = "look-at";
  const auto back = histvs::sim::compareOptionsFromJson(histvs::sim::toJson(o));
  EXPECT_EQ(back.draws_kind, "look-at");
  EXPECT_EQ(back.max_roll_deg, 30);
  nlohmann::json old = histvs::sim::toJson(o);
  old.erase("draws_kind");
  old.erase("max_roll_deg");
  EXPECT_EQ(histvs::sim::compareOptionsFromJson(old).draws_kind, "ball");
}

