#include "histvs/visp/conversions.hpp"

#include "histvs/error.hpp"

namespace histvs::visp {

GreyView view(const vpImage<unsigned char>& image) {
  return GreyView(image.bitmap, static_cast<int>(image.getWidth()), static_cast<int>(image.getHeight()));
}

DepthView depthView(const vpImage<float>& depth) {
  return DepthView(depth.bitmap, static_cast<int>(depth.getWidth()), static_cast<int>(depth.getHeight()));
}

CameraParameters cameraParameters(const vpCameraParameters& cam) {
  if (cam.get_projModel() != vpCameraParameters::perspectiveProjWithoutDistortion)
    detail::fail("histvs models a pinhole camera without distortion; these vpCameraParameters have a distortion "
                 "model (kud = ", cam.get_kud(), "): undistort the images and pass the undistorted parameters.");
  CameraParameters c{cam.get_px(), cam.get_py(), cam.get_u0(), cam.get_v0()};
  c.validate();
  return c;
}

vpCameraParameters toVisp(const CameraParameters& camera) {
  return vpCameraParameters(camera.px, camera.py, camera.u0, camera.v0);
}

Pose pose(const vpHomogeneousMatrix& M) {
  Pose out = Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) out.linear()(r, c) = M[static_cast<unsigned>(r)][static_cast<unsigned>(c)];
    out.translation()(r) = M[static_cast<unsigned>(r)][3];
  }
  return out;
}

vpHomogeneousMatrix toVisp(const Pose& M) {
  vpHomogeneousMatrix out;
  for (unsigned r = 0; r < 3; ++r) {
    for (unsigned c = 0; c < 3; ++c) out[r][c] = M.linear()(static_cast<int>(r), static_cast<int>(c));
    out[r][3] = M.translation()(static_cast<int>(r));
  }
  return out;
}

vpColVector toVisp(const Vector6d& v) {
  vpColVector out(6);
  for (unsigned i = 0; i < 6; ++i) out[i] = v(static_cast<int>(i));
  return out;
}

Vector6d velocity(const vpColVector& v) {
  if (v.getRows() != 6) detail::fail("A velocity screw has 6 components, got ", v.getRows(), ".");
  Vector6d out;
  for (unsigned i = 0; i < 6; ++i) out(static_cast<int>(i)) = v[i];
  return out;
}

}  // namespace histvs::visp
