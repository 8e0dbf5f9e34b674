// Replaying a recorded sequence through the servo (histvs/replay.hpp,
// docs/replay.md): histvs.replay steps a servo through frames a Python
// iterable hands out (with the simulator, a RecordedSequence read from files
// as `histvs replay` reads them: sim/python/recordings.cpp). The servo runs
// with the GIL released; the GIL is taken back only to get the next frame
// and to call progress.
#include <cmath>

#include "bindings.hpp"
#include "histvs/report.hpp"

namespace histvs::python {

namespace {

py::object orNone(const std::optional<double>& v) { return v ? py::cast(*v) : py::none(); }

// The frame the simulator's reader finds in an object (a LoadedFrame), if any.
std::optional<RecordedFrame> readerFrame(py::handle item, double z) {
  return replayFrameReader() ? replayFrameReader()(item, z) : std::nullopt;
}

// A frame from Python: one the reader knows, or a tuple (image, depth or
// None, cMo or None).
PyFrame frameFrom(py::handle item, const char* what, int width, int height, double z) {
  PyFrame f;
  f.holder = py::reinterpret_borrow<py::object>(item);
  if (std::optional<RecordedFrame> r = readerFrame(item, z)) {
    const GreyView& image = r->frame.image;
    if (image.width != width || image.height != height)
      detail::fail(what, " is ", image.width, " x ", image.height, ", expected ", width, " x ", height, ".");
    f.frame = std::move(*r);
    return f;
  }
  if (!py::isinstance<py::tuple>(item) || py::len(item) != 3)
    detail::fail(what, " must be a histvs.LoadedFrame or a tuple (image, depth or None, cMo or None), got ",
                 Py_TYPE(item.ptr())->tp_name, ".");
  const auto t = py::reinterpret_borrow<py::tuple>(item);
  try {
    f.frame.frame = frameOf(t[0], t[1], z, width, height);
    if (!t[2].is_none()) f.frame.cMo = t[2].cast<Pose>();
  } catch (const InvalidArgument& e) {
    detail::fail(what, ": ", e.what());
  }
  return f;
}

// The desired frame's image size.
std::pair<int, int> sizeOf(py::handle desired) {
  if (const std::optional<RecordedFrame> r = readerFrame(desired, 1.0)) return {r->frame.image.width, r->frame.image.height};
  if (!py::isinstance<py::tuple>(desired) || py::len(desired) != 3)
    detail::fail("desired must be a histvs.LoadedFrame or a tuple (image, depth or None, cMo or None), got ",
                 Py_TYPE(desired.ptr())->tp_name, ".");
  const GreyView v = greyView(py::reinterpret_borrow<py::tuple>(desired)[0], "desired image");
  return {v.width, v.height};
}

// The constant Z: given, or the median of the desired depth map.
double constantZ(py::handle desired, py::handle z, int width, int height) {
  if (!z.is_none()) {
    const double v = z.cast<double>();
    if (!(std::isfinite(v) && v > 0)) detail::fail("z must be a positive depth in metres, got ", v, ".");
    return v;
  }
  DepthView depth;
  if (const std::optional<RecordedFrame> r = readerFrame(desired, 1.0)) {
    depth = r->frame.depth_map;
  } else {
    const py::handle d = py::reinterpret_borrow<py::tuple>(desired)[1];
    if (!d.is_none()) depth = depthView(d, "desired depth", width, height);
  }
  if (const std::optional<double> m = depth.empty() ? std::nullopt : medianDepth(depth)) return *m;
  detail::fail("replay needs the scene's depth for the constant-depth interaction: pass z (metres), or a desired "
               "depth map that measures some pixels.");
}

py::dict columns(const ReplayResult& r) {
  const auto n = static_cast<Eigen::Index>(r.records.size());
  const double nan = std::nan("");
  Eigen::VectorXi frame(n), number(n), stage(n), iteration(n), restarted(n);
  Eigen::VectorXd error(n), goal_t(n), goal_r(n), angle(n), angle_t(n), angle_r(n), predicted(n), measured(n);
  Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> v(n, 6);
  py::list status;
  auto value = [nan](const std::optional<double>& x) { return x ? *x : nan; };
  for (Eigen::Index i = 0; i < n; ++i) {
    const ReplayRecord& rec = r.records[static_cast<std::size_t>(i)];
    frame(i) = rec.frame;
    number(i) = rec.number;
    stage(i) = rec.step.stage;
    iteration(i) = rec.step.iteration;
    restarted(i) = rec.restarted ? 1 : 0;
    error(i) = rec.step.feature_error;
    v.row(i) = rec.step.velocity.transpose();
    goal_t(i) = rec.to_goal ? rec.to_goal->translation_m : nan;
    goal_r(i) = rec.to_goal ? rec.to_goal->rotation_deg : nan;
    angle(i) = value(rec.angle_deg);
    angle_t(i) = value(rec.translation_angle_deg);
    angle_r(i) = value(rec.rotation_angle_deg);
    predicted(i) = value(rec.predicted_change);
    measured(i) = value(rec.measured_change);
    status.append(toString(rec.step.status));
  }
  py::dict d;
  d["frame"] = frame;
  d["number"] = number;
  d["status"] = status;
  d["stage"] = stage;
  d["iteration"] = iteration;
  d["restarted"] = restarted;
  d["feature_error"] = error;
  d["velocity"] = v;
  d["goal_translation_m"] = goal_t;
  d["goal_rotation_deg"] = goal_r;
  d["angle_deg"] = angle;
  d["translation_angle_deg"] = angle_t;
  d["rotation_angle_deg"] = angle_r;
  d["predicted_change"] = predicted;
  d["measured_change"] = measured;
  return d;
}

void bindResult(py::module_& m) {
  py::class_<ReplayRecord>(m, "ReplayRecord", "One frame of a replay (histvs/replay.hpp).")
      .def_readonly("frame", &ReplayRecord::frame, "The frame's index in the replay (0-based).")
      .def_readonly("number", &ReplayRecord::number, "The frame's number in the recording (a file's), or its index.")
      .def_readonly("step", &ReplayRecord::step, "What the servo's step returned: velocity, status, message, ...")
      .def_property_readonly(
          "velocity", [](const ReplayRecord& r) { return Vector6d(r.step.velocity); },
          "The commanded velocity (vx, vy, vz, wx, wy, wz), camera frame.")
      .def_property_readonly(
          "status", [](const ReplayRecord& r) { return r.step.status; }, "The step's status.")
      .def_readonly("restarted", &ReplayRecord::restarted, "The servo was started again before this frame.")
      .def_property_readonly(
          "to_goal", [](const ReplayRecord& r) { return r.to_goal ? py::cast(*r.to_goal) : py::none(); },
          "PoseError of the displacement to the goal (with poses), else None.")
      .def_property_readonly(
          "goal_twist",
          [](const ReplayRecord& r) { return r.goal_twist ? py::cast(Vector6d(*r.goal_twist)) : py::none(); },
          "The twist (v*, w*) that reaches the goal in unit time, camera frame (with poses), else None.")
      .def_property_readonly(
          "angle_deg", [](const ReplayRecord& r) { return orNone(r.angle_deg); },
          "Angle between the command and goal_twist, translations over Z (docs/replay.md [goal-angle]), or None.")
      .def_property_readonly(
          "translation_angle_deg", [](const ReplayRecord& r) { return orNone(r.translation_angle_deg); },
          "The same over the translations alone, or None.")
      .def_property_readonly(
          "rotation_angle_deg", [](const ReplayRecord& r) { return orNone(r.rotation_angle_deg); },
          "The same over the rotations alone, or None.")
      .def_property_readonly(
          "predicted_change", [](const ReplayRecord& r) { return orNone(r.predicted_change); },
          "Change of the stage's |e|^2 to the next frame as its interaction predicts it (docs/replay.md "
          "[predicted-change]), or None.")
      .def_property_readonly(
          "measured_change", [](const ReplayRecord& r) { return orNone(r.measured_change); },
          "The same change as measured, or None.");

  py::class_<ReplayResult>(m, "ReplayResult", "A replay: one ReplayRecord per frame and their summary.")
      .def_readonly("method", &ReplayResult::method, "The method's name.")
      .def_readonly("constant_z", &ReplayResult::constant_z, "The constant depth Z of the frames, m.")
      .def_readonly("records", &ReplayResult::records, "The ReplayRecord of every frame (a new list).")
      .def_readonly("restarts", &ReplayResult::restarts, "How often the servo was started again.")
      .def_readonly("ended_early", &ReplayResult::ended_early, "The servo stopped with restart=False.")
      .def_property_readonly("median_angle_deg", [](const ReplayResult& r) { return orNone(r.medianAngleDeg()); },
                             "Median angle to the goal over the frames that have one, or None.")
      .def_property_readonly("angle_count", &ReplayResult::angleCount, "Frames with an angle to the goal.")
      .def_property_readonly("angles_below_90", &ReplayResult::anglesBelow90, "Of which below 90 degrees.")
      .def_property_readonly("change_correlation",
                             [](const ReplayResult& r) { return orNone(r.changeCorrelation()); },
                             "Correlation of the predicted and measured changes, or None.")
      .def_property_readonly("change_count", &ReplayResult::changeCount, "Frames with both changes.")
      .def_property_readonly("change_signs_agree", &ReplayResult::changeSignsAgree, "Of which with the same sign.")
      .def("columns", &columns,
           "The records as columns: a dict of NumPy arrays (velocity is N x 6; NaN where a value is unknown) and "
           "the list of statuses, for plotting.")
      .def("to_json", [](const ReplayResult& r) { return toPython(toJson(r)); },
           "The summary as histvs replay writes it into replay.json (without the set-up), as a dict.")
      .def("to_csv", &replayCsv, "One CSV row per frame, as histvs replay writes replay.csv.");
}

}  // namespace

ReplayFrameReader& replayFrameReader() {
  static ReplayFrameReader reader;
  return reader;
}

void bindReplay(py::module_& m) {
  bindResult(m);
  m.def(
      "replay",
      [](py::handle desired, py::iterable frames, const CameraParameters& camera, py::handle method, py::handle z,
         const StopRules& stop, bool restart, py::handle progress) {
        const Method meth = methodOf(method);
        const auto [width, height] = sizeOf(desired);
        const double constant_z = constantZ(desired, z, width, height);
        const PyFrame want = frameFrom(desired, "desired", width, height, constant_z);
        py::iterator it = py::iter(frames);
        PyFrame current;
        const FrameSource next = [&](int k, RecordedFrame& out) {
          py::gil_scoped_acquire gil;
          if (it == py::iterator::sentinel()) return false;
          const std::string what = "frame " + std::to_string(k);
          current = frameFrom(*it, what.c_str(), width, height, constant_z);
          ++it;
          out = current.frame;
          return true;
        };
        ReplayProgress cb;
        if (!progress.is_none())
          cb = [progress](const ReplayRecord& r) {
            py::gil_scoped_acquire gil;
            progress(r);
          };
        ReplayOptions options;
        options.restart = restart;
        // The frames' Python objects are released after the GIL is taken back.
        py::gil_scoped_release nogil;
        return replay(meth, camera, width, height, stop, want.frame, next, options, cb);
      },
      py::arg("desired"), py::arg("frames"), py::arg("camera"), py::arg("method") = "kernel-photometric",
      py::arg("z") = py::none(), py::arg("stop") = StopRules{}, py::arg("restart") = true,
      py::arg("progress") = py::none(),
      "Steps a servo of `method` through `frames` (an iterable of tuples (image, depth or None, cMo or None); "
      "with the simulator, a histvs.RecordedSequence) after setting the desired frame (a tuple, or with the "
      "simulator a LoadedFrame), as a live loop "
      "would: what it commands at each frame and, with poses, the angle to the true direction to the goal "
      "(docs/replay.md). z: the constant depth (default: the median of the desired depth map). restart: start "
      "the servo again after it stops (else end there). progress(record) is called after each frame. Returns "
      "a ReplayResult.");
}

}  // namespace histvs::python
