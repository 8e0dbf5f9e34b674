// histvs replay: a recorded sequence (images or a video, optionally depth
// maps and camera poses) through the servo, frame by frame, as a live loop
// would step it: what it would command at each frame and, with poses, how
// that compares with the true way to the goal (docs/replay.md). Writes
// replay.csv, replay.json, desired.png and the figure.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "histvs/error.hpp"
#include "histvs/opencv_interop.hpp"
#include "histvs/replay.hpp"
#include "histvs/report.hpp"
#include "histvs_sim/files/atomic_file.hpp"
#include "histvs_sim/files/method_files.hpp"
#include "histvs_sim/files/recorded_sequence.hpp"
#include "parse.hpp"
#include "plot_script.hpp"

namespace histvs::cli {

namespace {

struct ReplayArgs {
  sim::SequenceOptions sequence;
  std::string camera, depth_camera, depth_extrinsics, pose_kind = "cMo";
  std::string desired, desired_frame, desired_depth, desired_pose;
  std::string method = "kernel-photometric", method_file, depth_mode;
  std::vector<std::string> sets;
  int depth_edge_radius = -1;
  double z = 0;
  StopRules stop;
  bool stop_at_final = false;
  std::string out = "out/replay";
  bool quiet = false, no_plots = false, dry_run = false;
};

struct Setup {
  Method method;
  CameraParameters camera;
  std::unique_ptr<sim::RecordedSequence> sequence;
  sim::LoadedFrame desired;
  double z = 0;
  std::string z_from;
  nlohmann::json json;
};

// The desired frame's number: an integer, or "last" (the last replayed).
int desiredNumber(const std::string& text, const sim::RecordedSequence& s) {
  if (text == "last") return s.numbers().back();
  std::size_t used = 0;
  int n = -1;
  try {
    n = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || n < 0)
    detail::fail("Option --desired-frame must be a frame number or 'last', got '", text, "'.");
  return n;
}

nlohmann::json cameraJson(const CameraParameters& c) {
  return {{"px", c.px}, {"py", c.py}, {"u0", c.u0}, {"v0", c.v0}};
}

Setup configure(ReplayArgs a) {
  Setup s;
  if (a.camera.empty())
    detail::fail("histvs replay needs the camera's intrinsics: --camera px,py,u0,v0 (pixels), as it was calibrated.");
  s.camera = parseCamera("--camera", a.camera);
  if (!a.depth_camera.empty()) a.sequence.depth_camera = parseCamera("--depth-camera", a.depth_camera);
  if (!a.depth_extrinsics.empty())
    a.sequence.colour_M_depth = poseFromVector(parsePose("--depth-extrinsics", a.depth_extrinsics));
  if (a.pose_kind != "cMo" && a.pose_kind != "wMc")
    detail::fail("Option --pose-kind must be cMo or wMc, got '", a.pose_kind, "'.");
  a.sequence.poses_wMc = a.pose_kind == "wMc";
  if (a.desired.empty() == a.desired_frame.empty())
    detail::fail("histvs replay needs the desired image: --desired FILE, or --desired-frame N|last for a frame of the "
                 "sequence.");
  if (!a.desired_frame.empty() && (!a.desired_depth.empty() || !a.desired_pose.empty()))
    detail::fail("--desired-depth and --desired-pose go with --desired FILE; a desired frame of the sequence has the "
                 "sequence's depth map and pose.");
  a.stop.validate();
  s.method = a.method_file.empty() ? method(a.method) : sim::readMethodFile(a.method_file);
  if (!a.depth_mode.empty()) setDepthMode(s.method, parse<DepthMode>(a.depth_mode));
  if (a.depth_edge_radius >= 0) setDepthEdgeRadius(s.method, a.depth_edge_radius);
  s.method = withOptions("--set", s.method, a.sets);
  s.method.validate();
  s.sequence = std::make_unique<sim::RecordedSequence>(a.sequence, s.camera);
  sim::RecordedSequence& seq = *s.sequence;
  std::string desired_source;
  if (!a.desired_frame.empty()) {
    const int n = desiredNumber(a.desired_frame, seq);
    s.desired = seq.load(n);
    desired_source = seq.source(n);
  } else {
    s.desired = seq.loadFiles(a.desired, a.desired_depth, a.desired_pose);
    desired_source = a.desired;
  }
  if (!(std::isfinite(a.z) && a.z >= 0)) detail::fail("Option --z must be a positive depth in metres, got ", a.z, ".");
  if (a.z > 0) {
    s.z = a.z;
    s.z_from = "--z";
  } else if (const std::optional<double> m = s.desired.depth.empty() ? std::nullopt : medianDepth(depthView(s.desired.depth))) {
    s.z = *m;
    s.z_from = "the median of the desired depth map";
  } else {
    detail::fail("histvs replay needs the scene's depth for the constant-depth interaction: --z Z (metres), or depth "
                 "maps (--depth-maps) whose desired one measures some pixels.");
  }
  const sim::SequenceOptions& o = seq.options();
  nlohmann::json in{{"images", o.images},
                    {"video", o.video},
                    {"frames", seq.numbers().size()},
                    {"first", seq.numbers().front()},
                    {"last", seq.numbers().back()},
                    {"step", o.step},
                    {"colour", o.colour},
                    {"depth_maps", o.depth},
                    {"depth_format", o.depth_format},
                    {"depth_scale", o.depth_scale},
                    {"poses", o.poses},
                    {"pose_kind", a.pose_kind}};
  if (o.colour_M_depth) {
    const Vector6d r = vectorFromPose(*o.colour_M_depth);
    in["depth_extrinsics"] = {r(0), r(1), r(2), r(3) * 180 / M_PI, r(4) * 180 / M_PI, r(5) * 180 / M_PI};
    in["depth_camera"] = cameraJson(o.depth_camera.value_or(s.camera));
  }
  s.json = {{"sequence", in},
            {"camera", cameraJson(s.camera)},
            {"image_size", {seq.width(), seq.height()}},
            {"desired", {{"source", desired_source},
                         {"depth", a.desired_frame.empty() ? a.desired_depth : o.depth},
                         {"pose", s.desired.cMo.has_value()}}},
            {"constant_z_m", s.z},
            {"constant_z_from", s.z_from},
            {"method_definition", toJson(s.method)},
            {"stop", toJson(a.stop)},
            {"restart", !a.stop_at_final}};
  return s;
}

int runReplay(const ReplayArgs& a) {
  Setup s = configure(a);
  sim::RecordedSequence& seq = *s.sequence;
  if (a.dry_run) {
    std::printf("%s\n", s.json.dump(2).c_str());
    return 0;
  }
  std::filesystem::create_directories(a.out);
  const auto path = [&](const char* f) { return (std::filesystem::path(a.out) / f).string(); };
  const std::size_t frames = seq.numbers().size();
  if (!a.quiet)
    std::fprintf(stderr, "histvs replay: %zu frames of %s against %s, method %s (%s), Z = %.4g m (%s)\n", frames,
                 (seq.options().video.empty() ? seq.options().images : seq.options().video).c_str(), s.json["desired"]["source"].get<std::string>().c_str(),
                 s.method.name.c_str(), s.method.stageNames().c_str(), s.z, s.z_from.c_str());
  sim::LoadedFrame current;
  const FrameSource next = [&](int k, RecordedFrame& out) {
    if (k >= static_cast<int>(frames)) return false;
    current = seq.load(seq.numbers()[static_cast<std::size_t>(k)]);
    out = current.view(s.z);
    return true;
  };
  const bool tty = ::isatty(STDERR_FILENO);
  const ReplayProgress progress = [&](const ReplayRecord& r) {
    if (a.quiet) return;
    const bool last = r.frame + 1 == static_cast<int>(frames);
    if (!tty && r.frame % 25 != 0 && !last) return;
    char angle[32] = "";
    if (r.angle_deg) std::snprintf(angle, sizeof angle, "  angle to goal %.1f deg", *r.angle_deg);
    std::fprintf(stderr, "%sframe %4d/%zu  stage %d  %-15s error %.4g  |v| %.3g%s%s", tty ? "\r" : "", r.frame + 1,
                 frames, r.step.stage + 1, toString(r.step.status).c_str(), r.step.feature_error, r.step.velocity.norm(),
                 angle, tty ? "   " : "\n");
    std::fflush(stderr);
  };
  ReplayOptions options;
  options.restart = !a.stop_at_final;
  const ReplayResult result =
      replay(s.method, s.camera, seq.width(), seq.height(), a.stop, s.desired.view(s.z), next, options, progress);
  if (tty && !a.quiet) std::fprintf(stderr, "\n");
  nlohmann::json j = s.json;
  j.update(toJson(result));
  sim::writeFileAtomic(path("replay.json"), j.dump(2) + "\n");
  sim::writeFileAtomic(path("replay.csv"), replayCsv(result));
  sim::writeImageAtomic(path("desired.png"), s.desired.image);
  std::printf("replay: %zu frames, %d restarts", result.records.size(), result.restarts);
  if (const std::optional<double> m = result.medianAngleDeg())
    std::printf(", median angle to the goal %.1f deg (%d of %d frames below 90 deg)", *m, result.anglesBelow90(),
                result.angleCount());
  if (const std::optional<double> c = result.changeCorrelation())
    std::printf(", predicted against measured change: correlation %.2f, signs agree in %d of %d", *c,
                result.changeSignsAgree(), result.changeCount());
  std::printf(" (report in %s)\n", a.out.c_str());
  if (!a.no_plots) runPlotScript("plot_replay.py", {a.out}, "histvs replay");
  return 0;
}

}  // namespace

void addReplayCommand(CLI::App& root, Run& run) {
  auto a = std::make_shared<ReplayArgs>();
  CLI::App* c = root.add_subcommand(
      "replay", "A recorded sequence through the servo: its command at each frame and, with poses, its angle to the goal");
  c->add_option("--images", a->sequence.images,
                "The frames: a file pattern with one integer conversion (Images/Image_%04d.pgm) or a folder of images");
  c->add_option("--video", a->sequence.video, "The frames: a video file (OpenCV's decoders)");
  c->add_option("--first", a->sequence.first, "First frame number (default: the first there is)");
  c->add_option("--last", a->sequence.last, "Last frame number (default: the last there is)");
  c->add_option("--step", a->sequence.step, "Replay every N-th frame")->capture_default_str();
  c->add_flag("--colour", a->sequence.colour, "Read the frames in colour (for the colour methods)");
  c->add_option("--camera", a->camera, "The camera's intrinsics px,py,u0,v0 (pixels)");
  c->add_option("--desired", a->desired, "The desired image, a file");
  c->add_option("--desired-frame", a->desired_frame, "Or the desired image as a frame of the sequence: N or last");
  c->add_option("--desired-depth", a->desired_depth, "With --desired: its depth map");
  c->add_option("--desired-pose", a->desired_pose, "With --desired: its pose file");
  c->add_option("--depth-maps", a->sequence.depth,
                "Depth maps numbered as the frames: a file pattern (16-bit PNG/TIFF, float32 .raw/.f32, ViSP's .bin)");
  c->add_option("--depth-format", a->sequence.depth_format, "auto | png16 | float32 | visp-bin")->capture_default_str();
  c->add_option("--depth-scale", a->sequence.depth_scale,
                "Metres per depth unit (default: 0.001 for 16-bit, 1 for float32, 0.000030518 for ViSP's .bin)");
  c->add_option("--depth-camera", a->depth_camera, "The depth camera's intrinsics px,py,u0,v0 (default: --camera)");
  c->add_option("--depth-extrinsics", a->depth_extrinsics,
                "The depth camera in the image camera's frame, tx,ty,tz,rx,ry,rz (m, deg): the maps are registered "
                "into the image camera");
  c->add_option("--poses", a->sequence.poses,
                "Camera poses: a file pattern numbered as the frames (4 x 4, 3 x 4 or 6 numbers each), or one file "
                "with a pose per line");
  c->add_option("--pose-kind", a->pose_kind, "cMo (the scene in the camera frame) | wMc (the camera in the world)")
      ->capture_default_str();
  c->add_option("--method", a->method, "The servo method: " + join(methodNames(), " | "))->capture_default_str();
  c->add_option("--method-file", a->method_file,
                "A method saved as JSON in place of --method (a run's summary.json, servo --dry-run's output, or "
                "Method.to_json())");
  c->add_option("--depth", a->depth_mode,
                "Depth mode of every stage: constant | exact (each frame's map) | desired (the desired map)");
  c->add_option("--depth-edge-radius", a->depth_edge_radius,
                "Occlusion-edge rule radius of the map modes (docs/derivation.md [edge-owner-rule]; 0: off)");
  c->add_option("--set", a->sets, kSetHelp);
  c->add_option("--z", a->z, "Constant depth Z in metres (default: the median of the desired depth map)");
  c->add_option("--max-iterations", a->stop.max_iterations, "The servo's iteration limit")->capture_default_str();
  c->add_option("--stop-velocity", a->stop.velocity, "Converged when |v| stays below this (0: never)")
      ->capture_default_str();
  c->add_option("--lost-untextured", a->stop.lost_untextured,
                "Scene lost when the untextured fraction exceeds the desired view's by this (0: never)")
      ->capture_default_str();
  c->add_option("--lost-rising", a->stop.lost_rising_iterations,
                "Scene lost when the feature error rises this many frames in a row (0: never)")
      ->capture_default_str();
  c->add_option("--workspace-radius", a->stop.workspace_radius,
                "Metres (0: none): the servo holds its commands within this of where its run started, by its own "
                "commands, and ends as workspace-limit when held there without progress (docs/derivation.md "
                "[workspace-hold])")
      ->capture_default_str();
  c->add_flag("--stop-at-final", a->stop_at_final,
              "End the replay when the servo stops (default: start it again for the next frame)");
  c->add_option("--out", a->out, "Output folder")->capture_default_str();
  c->add_flag("--quiet", a->quiet, "No progress line");
  c->add_flag("--no-plots", a->no_plots, "Do not draw the figure");
  c->add_flag("--dry-run", a->dry_run, "Validate the options, print the set-up as JSON, do not run");
  c->footer("Methods:\n" + describeMethods());
  c->callback([&run, a] { run = [a] { return runReplay(*a); }; });
}

}  // namespace histvs::cli
