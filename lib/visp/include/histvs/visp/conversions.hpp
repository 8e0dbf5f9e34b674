#pragma once
// ViSP's types to histvs's and back. Images are viewed, never copied: the
// views stay valid while the vpImage lives and is not resized.
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>

#include "histvs/camera.hpp"
#include "histvs/image_view.hpp"
#include "histvs/pose.hpp"

namespace histvs::visp {

// A view of the image's pixels (row-major, stride = width).
GreyView view(const vpImage<unsigned char>& image);
// A view of a depth map in metres (camera-frame Z per pixel).
DepthView depthView(const vpImage<float>& depth);

// vpCameraParameters' px, py, u0, v0. Throws InvalidArgument for a model with
// distortion: histvs models a pinhole camera, so undistort the images first.
CameraParameters cameraParameters(const vpCameraParameters& cam);
vpCameraParameters toVisp(const CameraParameters& camera);

Pose pose(const vpHomogeneousMatrix& M);
vpHomogeneousMatrix toVisp(const Pose& M);

// A velocity screw (v, w) as ViSP's 6-vector and back.
vpColVector toVisp(const Vector6d& v);
// Throws InvalidArgument unless v has 6 rows.
Vector6d velocity(const vpColVector& v);

}  // namespace histvs::visp
