#pragma once
// What the binding files of the histvs Python module share: the casters
// that turn the library's enums into their spellings (names.hpp) and poses
// into 4 x 4 NumPy arrays, the zero-copy views of NumPy images, the Python
// face of the servo, one bind function per area, and what the optional
// simulator part (sim/python, bindSimulator) adds to the library's loop and
// replay. The library's part needs no header of the simulator's.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "histvs/control_law.hpp"
#include "histvs/depth_mode.hpp"
#include "histvs/error.hpp"
#include "histvs/histogram_servo_feature.hpp"
#include "histvs/method.hpp"
#include "histvs/names.hpp"
#include "histvs/pose.hpp"
#include "histvs/servo.hpp"
#include "histvs/servo_loop.hpp"
#include "histvs/stage_options.hpp"
#include "histvs/window_layout.hpp"
#include "histvs/replay.hpp"

// Method::stages is bound as a list whose items are the stages themselves,
// so that method.stages[0].histogram.bins = 8 edits the method.
PYBIND11_MAKE_OPAQUE(std::vector<histvs::Stage>)

namespace pybind11::detail {

// Every enum of the library crosses the boundary as its one spelling
// (names.hpp): "levenberg-marquardt", "stage-switched". An unknown word
// raises ValueError with the library's sentence listing the known ones.
template <class E>
struct spelling_caster {
  PYBIND11_TYPE_CASTER(E, const_name("str"));
  bool load(handle src, bool) {
    if (!isinstance<str>(src)) return false;
    value = histvs::parse<E>(src.cast<std::string>());
    return true;
  }
  static handle cast(E v, return_value_policy, handle) { return str(histvs::toString(v)).release(); }
};

template <>
struct type_caster<histvs::kernels::GradientFilter> : spelling_caster<histvs::kernels::GradientFilter> {};
template <>
struct type_caster<histvs::kernels::JacobianForm> : spelling_caster<histvs::kernels::JacobianForm> {};
template <>
struct type_caster<histvs::WindowShape> : spelling_caster<histvs::WindowShape> {};
template <>
struct type_caster<histvs::HistogramLaw> : spelling_caster<histvs::HistogramLaw> {};
template <>
struct type_caster<histvs::ControlLaw> : spelling_caster<histvs::ControlLaw> {};
template <>
struct type_caster<histvs::DepthMode> : spelling_caster<histvs::DepthMode> {};
template <>
struct type_caster<histvs::Implementation> : spelling_caster<histvs::Implementation> {};
template <>
struct type_caster<histvs::StageKind> : spelling_caster<histvs::StageKind> {};
template <>
struct type_caster<histvs::ServoStatus> : spelling_caster<histvs::ServoStatus> {};
template <>
struct type_caster<histvs::ColourSpace> : spelling_caster<histvs::ColourSpace> {};
template <>
struct type_caster<histvs::FeatureWeighting> : spelling_caster<histvs::FeatureWeighting> {};
template <>
struct type_caster<histvs::MiHessian> : spelling_caster<histvs::MiHessian> {};
template <>
struct type_caster<histvs::MiHessianForm> : spelling_caster<histvs::MiHessianForm> {};

// A pose (Eigen::Isometry3d) is a 4 x 4 homogeneous matrix of float64 in
// Python, in either direction: copied, since it is 16 numbers.
template <>
struct type_caster<histvs::Pose> {
  PYBIND11_TYPE_CASTER(histvs::Pose, const_name("numpy.ndarray"));
  bool load(handle src, bool convert);
  static handle cast(const histvs::Pose& p, return_value_policy, handle);
};

}  // namespace pybind11::detail

namespace histvs::python {

namespace py = pybind11;

// --- images.cpp: NumPy arrays as the library's image views ---------------

// A view of a 2-D NumPy array of T, without a copy. `what` names the array
// in the ValueError raised when its dtype, dimensions, shape (when width >=
// 0: it must be height x width) or strides are not what the library reads:
// each row's pixels adjacent, rows any whole number of elements apart.
GreyView greyView(py::handle array, const char* what, int width = -1, int height = -1);
DepthView depthView(py::handle array, const char* what, int width, int height);
ImageView<double> intensityView(py::handle array, const char* what, int width, int height);
// The frame of (image, depth or None, z), checked against the size; colour,
// when not None, is a sequence of three uint8 arrays R, G, B (a (3, height,
// width) array is one), each viewed as the image is.
Frame frameOf(py::handle image, py::handle depth, double z, int width, int height, py::handle colour = py::none());

// --- shared helpers ----------------------------------------------------------

// messages.cpp: a library sentence with its C++ names as Python spells them
// (setDesired -> set_desired) and its pixels (u, v) as [row, column].
std::string pythonSentence(const std::string& message);

// nlohmann::json to the Python value it spells (dict, list, str, number).
py::object toPython(const nlohmann::json& j);
// A dict, list or scalar of JSON's types as nlohmann::json (through the json module).
nlohmann::json fromPython(const py::object& o);

// A Python progress callback (None: none) for the C++ loop, which calls it
// with the GIL released: it takes the GIL for each call.
ProgressCallback progressOf(py::handle progress);

// A method given by name or as a Method.
Method methodOf(py::handle method);

// copy.copy and copy.deepcopy for a value type.
template <class T, class... Extra>
void copyable(py::class_<T, Extra...>& c) {
  c.def("__copy__", [](const T& self) { return T(self); }, "A copy of this value.");
  c.def("__deepcopy__", [](const T& self, py::dict) { return T(self); }, py::arg("memo"), "A copy of this value.");
}

// The servo as Python sees it: histvs::Servo with the camera and image size
// it was built for, so that frames are checked against them.
struct PyServo {
  PyServo(const Method& method, const CameraParameters& c, int w, int h, const StopRules& stop, const RobotModel& robot)
      : servo(method, c, w, h, stop, robot), camera(c), width(w), height(h) {}
  Servo servo;
  CameraParameters camera;
  int width, height;
  // The z of the last set_desired, which step takes when given none.
  double desired_z = 1.0;
};

// A frame of a replay from Python, and the object it came from, kept until
// the next frame replaces it.
struct PyFrame {
  py::object holder;
  RecordedFrame frame;
};

// What the simulator part teaches the library's replay about its own frame
// type (histvs.LoadedFrame): the frame an object holds, as views of its
// buffers at the constant depth z, or nothing for an object that is not one
// (the replay then reads a tuple (image, depth or None, cMo or None)).
using ReplayFrameReader = std::function<std::optional<RecordedFrame>(py::handle item, double z)>;
ReplayFrameReader& replayFrameReader();

// --- one bind function per area, in the order module.cpp calls them --------
void bindGeometry(py::module_& m);  // camera, poses
void bindFeatures(py::module_& m);  // HistogramGrid, Matusita, Photometric, features
void bindLaws(py::module_& m);      // ControlOptions, velocity, VelocityLaw
void bindRobot(py::module_& m);     // VelocityLimits, RobotModel
void bindMethods(py::module_& m);   // Stage, Method, the registry
void bindServo(py::module_& m);     // StopRules, Servo, Step
void bindLoop(py::module_& m);      // LoopOptions, run_servo, Python plants and the C++ Plant base
void bindReplay(py::module_& m);    // replay, its records
// The simulator's part (sim/python/simulator.cpp) when the module is built
// with it, else nothing (lib/python/no_simulator.cpp); sets has_simulator.
void bindSimulator(py::module_& m);

}  // namespace histvs::python
