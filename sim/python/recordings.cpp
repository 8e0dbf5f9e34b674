// Recorded sequences on disk for the replay (docs/replay.md):
// RecordedSequence reads them as `histvs replay` does, LoadedFrame is one of
// their frames, and the replay's frame reader (bindings.hpp) lets
// histvs.replay take LoadedFrames where it takes tuples.
#include "histvs_sim/files/recorded_sequence.hpp"
#include "sim_bindings.hpp"

namespace histvs::python {

namespace {

void bindSequence(py::module_& m) {
  py::class_<sim::LoadedFrame>(m, "LoadedFrame", "One frame of a RecordedSequence, with its own buffers.")
      .def_readonly("number", &sim::LoadedFrame::number, "The frame's number in the sequence (-1: a file of its own).")
      .def_property_readonly(
          "image", [](const sim::LoadedFrame& f) { return matToArray(f.image); }, "The grey image (a new uint8 array).")
      .def_property_readonly(
          "depth", [](const sim::LoadedFrame& f) { return f.depth.empty() ? py::object(py::none()) : matToArray(f.depth); },
          "The depth map in metres in the image's pixels, registered (a new float32 array), or None.")
      .def_property_readonly(
          "cMo", [](const sim::LoadedFrame& f) { return f.cMo ? py::cast(*f.cMo) : py::none(); },
          "The recorded pose (cMo, 4 x 4), or None.");

  py::class_<sim::RecordedSequence>(m, "RecordedSequence",
                                    "A recorded sequence on disk, read as histvs replay reads it (docs/replay.md).")
      .def(py::init([](const CameraParameters& camera, const std::string& images, const std::string& video, int first,
                       int last, int step, bool colour, const std::string& depth_maps, const std::string& depth_format,
                       double depth_scale, std::optional<CameraParameters> depth_camera, std::optional<Pose> depth_extrinsics,
                       const std::string& poses, const std::string& pose_kind) {
             sim::SequenceOptions o;
             o.images = images;
             o.video = video;
             o.first = first;
             o.last = last;
             o.step = step;
             o.colour = colour;
             o.depth = depth_maps;
             o.depth_format = depth_format;
             o.depth_scale = depth_scale;
             o.depth_camera = depth_camera;
             o.colour_M_depth = depth_extrinsics;
             o.poses = poses;
             if (pose_kind != "cMo" && pose_kind != "wMc")
               detail::fail("pose_kind must be 'cMo' or 'wMc', got '", pose_kind, "'.");
             o.poses_wMc = pose_kind == "wMc";
             py::gil_scoped_release nogil;
             return std::make_unique<sim::RecordedSequence>(o, camera);
           }),
           py::arg("camera"), py::kw_only(), py::arg("images") = "", py::arg("video") = "", py::arg("first") = -1,
           py::arg("last") = -1, py::arg("step") = 1, py::arg("colour") = false, py::arg("depth_maps") = "",
           py::arg("depth_format") = "auto", py::arg("depth_scale") = 0.0, py::arg("depth_camera") = py::none(),
           py::arg("depth_extrinsics") = py::none(), py::arg("poses") = "", py::arg("pose_kind") = "cMo",
           "images: a file pattern ('Images/Image_%04d.pgm') or a folder; or video: a video file. depth_maps: a "
           "pattern of depth files numbered as the frames (16-bit PNG/TIFF, float32 .raw/.f32, ViSP's .bin); "
           "depth_extrinsics: the depth camera's pose in the image camera's frame (4 x 4), to register the maps; "
           "poses: a pattern of pose files or one file with a pose per line. Raises ValueError naming what is "
           "missing or bad.")
      .def_property_readonly(
          "numbers", [](const sim::RecordedSequence& s) { return s.numbers(); }, "The frame numbers replayed, in order.")
      .def_property_readonly("width", &sim::RecordedSequence::width, "Image width, pixels.")
      .def_property_readonly("height", &sim::RecordedSequence::height, "Image height, pixels.")
      .def("source", &sim::RecordedSequence::source, py::arg("number"), "Where frame `number` comes from.")
      .def(
          "load",
          [](sim::RecordedSequence& s, int number) {
            py::gil_scoped_release nogil;
            return s.load(number);
          },
          py::arg("number"), "Frame `number` (any frame of the sequence) as a LoadedFrame.")
      .def("__len__", [](const sim::RecordedSequence& s) { return s.numbers().size(); })
      .def(
          "__iter__",
          [](py::object self) {
            auto& s = self.cast<sim::RecordedSequence&>();
            py::list frames;
            for (int n : s.numbers()) frames.append(n);
            return py::iter(py::module_::import("builtins").attr("map")(self.attr("load"), frames));
          },
          "The frames of numbers, loaded one at a time.");
}

// The replay reads a LoadedFrame as views of its buffers.
void readLoadedFrames() {
  replayFrameReader() = [](py::handle item, double z) -> std::optional<RecordedFrame> {
    if (!py::isinstance<sim::LoadedFrame>(item)) return std::nullopt;
    return item.cast<const sim::LoadedFrame&>().view(z);
  };
}

}  // namespace

void bindRecordings(py::module_& m) {
  bindSequence(m);
  readLoadedFrames();
}

}  // namespace histvs::python
