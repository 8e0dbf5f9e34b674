// The camera's intrinsics and the poses (docs/derivation.md [pinhole],
// [pose-error], [exp-map]). Poses are 4 x 4 NumPy arrays; the products and
// inverses here are the library's own (Eigen's isometry arithmetic), so a
// loop written in Python that composes poses through them integrates the
// camera bit for bit as the C++ simulator does.
#include <cstdio>

#include "bindings.hpp"

namespace histvs::python {

void bindGeometry(py::module_& m) {
  py::class_<CameraParameters> cam(m, "Camera", "Pinhole intrinsics in pixels: u = u0 + px x, v = v0 + py y.");
  cam.def(py::init<>(), "The paper's camera: px = py = 386, u0 = 160, v0 = 120 (320 x 240 images).")
      .def(py::init([](double px, double py, double u0, double v0) { return CameraParameters{px, py, u0, v0}; }),
           py::arg("px"), py::arg("py"), py::arg("u0"), py::arg("v0"), "Intrinsics from focal lengths and principal point (pixels).")
      .def_readwrite("px", &CameraParameters::px, "Focal length along u, pixels.")
      .def_readwrite("py", &CameraParameters::py, "Focal length along v, pixels.")
      .def_readwrite("u0", &CameraParameters::u0, "Principal point u, pixels.")
      .def_readwrite("v0", &CameraParameters::v0, "Principal point v, pixels.")
      .def("validate", &CameraParameters::validate, "Raises ValueError unless px, py are finite and positive and u0, v0 finite.")
      .def("__repr__", [](const CameraParameters& c) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "Camera(px=%g, py=%g, u0=%g, v0=%g)", c.px, c.py, c.u0, c.v0);
        return std::string(buf);
      });
  copyable(cam);

  py::class_<PoseError> pe(m, "PoseError", "Size of a displacement: translation norm (m) and rotation angle (deg).");
  pe.def(py::init([](double t, double r) { return PoseError{t, r}; }), py::arg("translation_m") = 0.0,
         py::arg("rotation_deg") = 0.0, "A pose error or a pair of thresholds.")
      .def_readwrite("translation_m", &PoseError::translation_m, "Translation norm, metres.")
      .def_readwrite("rotation_deg", &PoseError::rotation_deg, "Rotation angle, degrees.")
      .def("__repr__", [](const PoseError& e) {
        char buf[120];
        std::snprintf(buf, sizeof buf, "PoseError(translation_m=%.6g, rotation_deg=%.6g)", e.translation_m,
                      e.rotation_deg);
        return std::string(buf);
      });
  copyable(pe);

  m.def("pose_from_vector", &poseFromVector, py::arg("r"),
        "The 4 x 4 pose of (tx, ty, tz, theta-u x, y, z): translation in metres, rotation as axis times angle in "
        "radians.");
  m.def("vector_from_pose", &vectorFromPose, py::arg("pose"),
        "The (tx, ty, tz, theta-u x, y, z) of a 4 x 4 pose: metres and radians.");
  m.def("rotation_from_theta_u", &rotationFromThetaU, py::arg("theta_u"),
        "The 3 x 3 rotation of a theta-u vector (axis times angle, radians).");
  m.def("theta_u_from_rotation", &thetaUFromRotation, py::arg("rotation"),
        "The theta-u vector (radians) of a 3 x 3 rotation.");
  m.def("exp_se3", &expSE3, py::arg("twist"),
        "exp of the twist (v, w): the displacement of a frame moving at that constant screw for unit time, as "
        "ViSP's vpExponentialMap::direct with dt = 1 (docs/derivation.md [exp-map]).");
  m.def("log_se3", &logSE3, py::arg("pose"), "The twist (v, w) whose exp_se3 is the pose.");
  m.def("pose_error", &poseError, py::arg("pose"),
        "The size of a displacement: PoseError(translation norm in m, rotation angle in deg).");
  m.def(
      "compose", [](const Pose& a, const Pose& b) { return Pose(a * b); }, py::arg("a"), py::arg("b"),
      "The product a b of two poses, in the library's arithmetic (aMc = aMb bMc).");
  m.def(
      "inverse", [](const Pose& a) { return Pose(a.inverse()); }, py::arg("pose"),
      "The inverse of a pose, in the library's arithmetic.");
}

}  // namespace histvs::python
