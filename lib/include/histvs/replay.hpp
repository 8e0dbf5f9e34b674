#pragma once
// Replaying a recorded sequence through the servo (docs/replay.md): what the
// servo would command at each frame of a sequence recorded without it, as a
// live loop would step it, and, where the camera's poses were recorded too,
// how each command compares with the true way to the goal and how well the
// servo's model predicts the change of its error from one frame to the next.
// A robot programmer's check before the servo moves their robot.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "histvs/method.hpp"
#include "histvs/servo.hpp"

namespace histvs {

// One recorded frame: what the camera saw, and where it was (cMo: the
// scene's frame in the camera frame) when that was recorded.
struct RecordedFrame {
  Frame frame;
  std::optional<Pose> cMo;
  // Its number in the recording (an image file's), for reports; -1: its
  // index in the replay.
  int number = -1;
};

// Hands out a sequence's frames in order: fills `out` with frame `index`
// (0, 1, ...) and returns true, or returns false after the last. The
// frame's buffers must stay valid until the next call.
using FrameSource = std::function<bool(int index, RecordedFrame& out)>;

struct ReplayOptions {
  // After a final status (the servo stopped: converged, stalled, scene
  // lost, ...), start the servo again from the desired frame for the next
  // frame (true), or end the replay at that frame (false).
  bool restart = true;
  // A frame closer to the goal than this (the norm of (t / Z, theta u) of
  // its displacement, docs/replay.md [goal-angle]) has no direction to it:
  // its angles are left out.
  double min_goal_distance = 1e-6;
  void validate() const;
};

struct ReplayRecord {
  int frame = 0;   // the index in the replay, from 0
  int number = 0;  // the recording's number (RecordedFrame::number), or the index
  // What Servo::step returned for this frame.
  ServoStep step;
  // The servo was started again (setDesired) before this frame.
  bool restarted = false;
  // With this frame's and the desired frame's poses: the displacement to
  // the goal (translation, rotation), the twist that reaches it in unit
  // time (v*, w*) in the camera frame, and the angles between the commanded
  // velocity and it: over the six components with translations divided by
  // the desired frame's constant Z, and over the translations and the
  // rotations alone (degrees, 0..180; docs/replay.md [goal-angle]). A zero
  // command or a frame at the goal has no angle.
  std::optional<PoseError> to_goal;
  std::optional<Vector6d> goal_twist;
  std::optional<double> angle_deg, translation_angle_deg, rotation_angle_deg;
  // With this frame's and the next frame's poses, for a stage whose normal
  // equations are unweighted (not robust, not combined): the change of
  // |e|^2, the squared norm of the stage's residual vector, from this frame
  // to the next, as the stage's interaction matrix predicts it for the
  // recorded motion xi between them (2 g.xi + xi' H xi) and as measured
  // (docs/replay.md [predicted-change]).
  std::optional<double> predicted_change, measured_change;
};

struct ReplayResult {
  std::string method;
  double constant_z = 0;  // the desired frame's
  std::vector<ReplayRecord> records;
  int restarts = 0;
  // The servo stopped and ReplayOptions::restart was false: the frames
  // after the last record were not replayed.
  bool ended_early = false;

  // Over the records that have them: the median of angle_deg and how many
  // are below 90 degrees (the command reduces the distance to the goal to
  // first order); the predicted and measured changes' correlation and how
  // often their signs agree.
  int angleCount() const;
  std::optional<double> medianAngleDeg() const;
  int anglesBelow90() const;
  int changeCount() const;
  std::optional<double> changeCorrelation() const;
  int changeSignsAgree() const;
};

// Called after each frame, with its record.
using ReplayProgress = std::function<void(const ReplayRecord&)>;

// Steps a servo of `method` (at the camera and image size, with the stop
// rules) through the frames `next` hands out, after setDesired(desired.frame)
// (the desired frame is read before the first frame, and copied where it is
// kept). The servo never sees a pose; the poses only judge its commands. Throws
// InvalidArgument on bad options, a bad frame (naming its index), or a
// method a frame cannot serve (a colour method on grey frames).
ReplayResult replay(const Method& method, const CameraParameters& camera, int width, int height,
                    const StopRules& stop, const RecordedFrame& desired, const FrameSource& next,
                    const ReplayOptions& options = {}, const ReplayProgress& progress = {});

// The angle in degrees (0..180) between two twists (v, w), the translations
// divided by z so that a translation of z weighs as one radian; none when
// either is zero.
std::optional<double> twistAngleDeg(const Vector6d& a, const Vector6d& b, double z);

// The median of a depth map's measured depths (positive and finite), the
// constant Z a replay defaults to; none when no pixel is measured.
std::optional<double> medianDepth(const DepthView& depth);

}  // namespace histvs
