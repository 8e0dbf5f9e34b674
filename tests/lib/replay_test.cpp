// histvs::replay (histvs/replay.hpp): a recorded sequence through the servo,
// frame by frame, as a live loop would step it, judged against the recorded
// poses; and the depth registration that recorded RGB-D maps need.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "histvs/depth_registration.hpp"
#include "histvs/error.hpp"
#include "histvs/replay.hpp"
#include "histvs/report.hpp"
#include "planar_view.hpp"

using namespace histvs;

namespace {

// What the planar renderer records along the straight path (in se(3)) from
// the camera at c*Mc = init to the goal: n frames, the last at the goal.
struct Recording {
  test::View view = test::paperView(test::Texture::klimt);
  std::vector<test::Image> images;
  std::vector<Pose> cMo;
};

Recording approach(const Vector6d& init, int n) {
  Recording r;
  const Vector6d xi = logSE3(poseFromVector(init));
  for (int k = 0; k < n; ++k) {
    const Pose cdMc = expSE3(xi * (1.0 - static_cast<double>(k) / (n - 1)));
    r.images.push_back(r.view.image(cdMc));
    r.cMo.push_back(r.view.cMo(cdMc));
  }
  return r;
}

RecordedFrame frameOf(const Recording& r, std::size_t k, bool pose) {
  RecordedFrame f;
  f.frame = Frame{greyView(r.images[k]), {}, r.view.distance};
  if (pose) f.cMo = r.cMo[k];
  return f;
}

FrameSource sourceOf(const Recording& r, bool poses) {
  return [&r, poses](int k, RecordedFrame& out) {
    if (k >= static_cast<int>(r.images.size())) return false;
    out = frameOf(r, static_cast<std::size_t>(k), poses);
    return true;
  };
}

const Vector6d kInit = (Vector6d() << 0.02, -0.015, 0.03, 2 * M_PI / 180, -3 * M_PI / 180, 4 * M_PI / 180).finished();

}  // namespace

TEST(Replay, StepsTheServoFrameByFrameAsALoopOfYourOwnWould) {
  const Recording r = approach(kInit, 12);
  const Method m = method("kernel-photometric");
  const ReplayResult out = replay(m, r.view.camera, 320, 240, {}, frameOf(r, 11, true), sourceOf(r, true));
  ASSERT_EQ(out.records.size(), 12u);
  Servo servo(m, r.view.camera, 320, 240);
  servo.setDesired(frameOf(r, 11, false).frame);
  for (std::size_t k = 0; k < 12; ++k) {
    const ServoStep s = servo.step(frameOf(r, k, false).frame);
    EXPECT_EQ(out.records[k].step.velocity, s.velocity) << "frame " << k;  // bit for bit
    EXPECT_EQ(out.records[k].step.status, s.status) << "frame " << k;
    EXPECT_EQ(out.records[k].frame, static_cast<int>(k));
    if (s.finished()) break;
  }
  EXPECT_EQ(out.method, "kernel-photometric");
  EXPECT_EQ(out.constant_z, 0.8);
}

TEST(Replay, RobustWeightsLeaveThePredictedChangeOut) {
  // Weights that move from frame to frame (Tukey's, on windows or tiles)
  // enter H and g: |e|^2 is then not the cost the normal equations model.
  const Recording r = approach(kInit, 6);
  const auto changes = [&](bool robust) {
    ZnccServoOptions z;
    z.robust = robust;
    Method m;
    m.stages = {Stage{z}};
    return replay(m, r.view.camera, 320, 240, {}, frameOf(r, 5, true), sourceOf(r, true)).changeCount();
  };
  EXPECT_EQ(changes(false), 5);
  EXPECT_EQ(changes(true), 0);
}

TEST(Replay, OnARecordedApproachTheCommandsPointToTheGoalAndTheModelPredictsTheError) {
  const Recording r = approach(kInit, 16);
  const ReplayResult out =
      replay(method("kernel-photometric"), r.view.camera, 320, 240, {}, frameOf(r, 15, true), sourceOf(r, true));
  ASSERT_EQ(out.records.size(), 16u);
  // Every frame but the last (at the goal, with no direction to it) has an angle.
  EXPECT_EQ(out.angleCount(), 15);
  EXPECT_FALSE(out.records.back().angle_deg.has_value());
  ASSERT_TRUE(out.records.back().to_goal.has_value());
  EXPECT_LT(out.records.back().to_goal->translation_m, 1e-12);
  ASSERT_TRUE(out.medianAngleDeg().has_value());
  // Not zero: the histogram law's step mixes a sideways translation with
  // the rotation that looks like it (docs/replay.md [goal-angle]).
  EXPECT_LT(*out.medianAngleDeg(), 60.0);
  EXPECT_EQ(out.anglesBelow90(), 15);
  // The first frame's distance to the goal is the offset's.
  EXPECT_NEAR(out.records.front().to_goal->translation_m, kInit.head<3>().norm(), 1e-9);
  // The histogram stage's interaction matrix predicts how |e|^2 changes
  // along the recorded motion (the last frame has no next one).
  EXPECT_EQ(out.changeCount(), 15);
  ASSERT_TRUE(out.changeCorrelation().has_value());
  EXPECT_GT(*out.changeCorrelation(), 0.9);
  EXPECT_GE(out.changeSignsAgree(), 13);
  EXPECT_FALSE(out.records.back().predicted_change.has_value());
  // The CSV has a row per frame and leaves the unknowns empty.
  const std::string csv = replayCsv(out);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 17);
  EXPECT_EQ(csv.find("nan"), std::string::npos);
  const nlohmann::json j = toJson(out);
  EXPECT_EQ(j["goal_angle"]["frames"], 15);
  EXPECT_DOUBLE_EQ(j["goal_angle"]["median_deg"].get<double>(), *out.medianAngleDeg());
}

TEST(Replay, WithoutPosesThereIsNoAngleAndNoPrediction) {
  const Recording r = approach(kInit, 6);
  const ReplayResult out =
      replay(method("kernel-photometric"), r.view.camera, 320, 240, {}, frameOf(r, 5, false), sourceOf(r, false));
  ASSERT_EQ(out.records.size(), 6u);
  EXPECT_EQ(out.angleCount(), 0);
  EXPECT_EQ(out.changeCount(), 0);
  EXPECT_FALSE(out.medianAngleDeg().has_value());
  EXPECT_TRUE(toJson(out)["goal_angle"]["median_deg"].is_null());
  EXPECT_GT(out.records.front().step.velocity.norm(), 0.0);
}

TEST(Replay, TheGoalAngleIsThatOfTheTwistsWithTranslationsOverZ) {
  Vector6d a, b;
  a << 0.1, 0, 0, 0, 0, 0;
  EXPECT_NEAR(*twistAngleDeg(a, 3 * a, 0.5), 0.0, 1e-6);
  EXPECT_NEAR(*twistAngleDeg(a, -a, 0.5), 180.0, 1e-6);
  b << 0, 0, 0, 0.2, 0, 0;  // a translation of Z weighs as one radian
  EXPECT_NEAR(*twistAngleDeg(a, b, 0.5), 90.0, 1e-9);
  b << 0, 0, 0, 0.2, 0, 0;
  a << 0.1, 0, 0, 0.2, 0, 0;  // (0.2, 0.2) against (0, 0.2) once the translation is over Z = 0.5
  EXPECT_NEAR(*twistAngleDeg(a, b, 0.5), 45.0, 1e-9);
  EXPECT_FALSE(twistAngleDeg(Vector6d::Zero(), b, 0.5).has_value());
  EXPECT_THROW(twistAngleDeg(a, b, 0.0), InvalidArgument);
}

TEST(Replay, RestartsTheServoAfterItStopsOrEndsTheReplayThere) {
  // Every frame is the goal: the velocity is zero at once; after
  // StopRules::velocity_patience frames the velocity rule switches to the
  // photometric stage, and after as many more the servo has converged.
  const Recording r = approach(Vector6d::Zero(), 8);
  StopRules stop;
  stop.velocity_patience = 3;
  const ReplayResult again =
      replay(method("kernel-photometric"), r.view.camera, 320, 240, stop, frameOf(r, 0, true), sourceOf(r, true));
  ASSERT_EQ(again.records.size(), 8u);
  EXPECT_EQ(again.records[2].step.status, ServoStatus::stage_switched);
  EXPECT_EQ(again.records[5].step.status, ServoStatus::converged);
  EXPECT_EQ(again.records[5].step.stage, 1);
  EXPECT_FALSE(again.records[5].restarted);
  EXPECT_TRUE(again.records[6].restarted);
  EXPECT_EQ(again.records[6].step.iteration, 0);
  EXPECT_EQ(again.records[6].step.stage, 0);
  EXPECT_EQ(again.restarts, 1);
  EXPECT_FALSE(again.ended_early);
  EXPECT_EQ(toJson(again)["statuses"]["converged"], 1);

  ReplayOptions o;
  o.restart = false;
  const ReplayResult once =
      replay(method("kernel-photometric"), r.view.camera, 320, 240, stop, frameOf(r, 0, true), sourceOf(r, true), o);
  EXPECT_EQ(once.records.size(), 6u);
  EXPECT_TRUE(once.ended_early);
  EXPECT_EQ(once.restarts, 0);
}

TEST(Replay, BadFramesAndMethodsAreRefusedWithASentence) {
  const Recording r = approach(kInit, 4);
  const test::Image small(320, 200, 90);
  const FrameSource wrong = [&](int k, RecordedFrame& out) {
    if (k > 3) return false;
    out = frameOf(r, static_cast<std::size_t>(k), false);
    if (k == 2) out.frame.image = greyView(small);
    return true;
  };
  try {
    replay(method("kernel-photometric"), r.view.camera, 320, 240, {}, frameOf(r, 3, false), wrong);
    FAIL() << "a frame of the wrong size was replayed";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("Frame 2: "), std::string::npos) << e.what();
  }
  try {
    replay(method("chromaticity-zncc"), r.view.camera, 320, 240, {}, frameOf(r, 3, false), sourceOf(r, false));
    FAIL() << "a colour method replayed grey frames";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("reads colour planes"), std::string::npos) << e.what();
  }
  EXPECT_THROW(replay(method("kernel-photometric"), r.view.camera, 320, 240, {}, frameOf(r, 3, false), {}),
               InvalidArgument);
  ReplayOptions o;
  o.min_goal_distance = -1;
  EXPECT_THROW(
      replay(method("kernel-photometric"), r.view.camera, 320, 240, {}, frameOf(r, 3, false), sourceOf(r, false), o),
      InvalidArgument);
}

TEST(DepthRegistration, APlaneSeenFromADepthCameraBesideTheImageCameraMovesByItsDisparity) {
  // docs/replay.md [depth-registration]: a plane 1 m away seen by a depth
  // camera 5 cm to the right (+x) of the image camera, same intrinsics. In
  // the image camera the map shifts right by px * 0.05 / 1 = 19.3 px (its
  // first column covers columns 19 and 20): the first 19 columns are not
  // measured, the rest see the plane at 1 m.
  const CameraParameters cam{386, 386, 160, 120};
  std::vector<float> plane(320 * 240, 1.0f), out;
  registerDepthMap(DepthView(plane.data(), 320, 240), cam, poseFromVector((Vector6d() << 0.05, 0, 0, 0, 0, 0).finished()),
                   cam, 320, 240, out);
  ASSERT_EQ(out.size(), plane.size());
  for (int v = 0; v < 240; ++v) {
    for (int u = 0; u < 19; ++u) EXPECT_EQ(out[static_cast<std::size_t>(v) * 320 + u], 0.0f) << u << ", " << v;
    for (int u = 19; u < 320; ++u) EXPECT_FLOAT_EQ(out[static_cast<std::size_t>(v) * 320 + u], 1.0f) << u << ", " << v;
  }
  // A nearer box before the plane: at 0.5 m it moves by 38.6 px, over
  // columns 179..218, the plane by 19.3, so the columns between 159 and 178
  // see plane the depth camera saw only behind the box: not measured.
  for (int v = 100; v < 140; ++v)
    for (int u = 140; u < 180; ++u) plane[static_cast<std::size_t>(v) * 320 + u] = 0.5f;
  registerDepthMap(DepthView(plane.data(), 320, 240), cam, poseFromVector((Vector6d() << 0.05, 0, 0, 0, 0, 0).finished()),
                   cam, 320, 240, out);
  EXPECT_FLOAT_EQ(out[120 * 320 + 200], 0.5f);
  EXPECT_EQ(out[120 * 320 + 170], 0.0f);
  EXPECT_FLOAT_EQ(out[120 * 320 + 230], 1.0f);
  EXPECT_FLOAT_EQ(out[60 * 320 + 170], 1.0f);  // above the box, the plane
  // No offset leaves the map as it was.
  registerDepthMap(DepthView(plane.data(), 320, 240), cam, Pose::Identity(), cam, 320, 240, out);
  for (std::size_t i = 0; i < out.size(); ++i) ASSERT_FLOAT_EQ(out[i], plane[i]) << i;
  // Bad depths are named.
  plane[5 * 320 + 7] = -1;
  try {
    registerDepthMap(DepthView(plane.data(), 320, 240), cam, Pose::Identity(), cam, 320, 240, out);
    FAIL() << "a negative depth was registered";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("(7, 5)"), std::string::npos) << e.what();
  }
}
