#pragma once
// Named closed-loop set-ups (presets), in four parts: the scene (what the
// camera looks at, and with which camera), the method (the library's servo
// method, histvs/method.hpp), the stopping rules and loop options, and the
// perturbations. The CLI and the studies start from one and change what
// they are told.
#include <memory>
#include <string>
#include <vector>

#include "histvs/method.hpp"
#include "histvs/servo_loop.hpp"
#include "histvs_sim/plant/perturbation.hpp"
#include "histvs_sim/plant/robot_setup.hpp"
#include "histvs_sim/raycast/raycast_renderer.hpp"
#include "histvs_sim/render/planar_renderer.hpp"

namespace histvs::sim {

struct Scene {
  CameraParameters camera;
  int width = 320, height = 240;
  // The plane, the texture stretched over it (empty path: the default
  // texture), and the desired camera: fronto-parallel at `distance_m`.
  double plane_width_m = 0.36, plane_height_m = 0.258;
  std::string texture_path;
  // A colour camera: the scene renders R, G and B (the planar texture read
  // in colour, the default one the colour Klimt, Klimt.ppm, or the
  // procedural colour texture; a ray-cast scene its textures' colour
  // files), the frames carry the planes, and their grey image is the luma.
  bool colour = false;
  double distance_m = 0.2;
  // A ray-cast scene (raycast/raycast_scene.hpp) in place of the plane: the
  // desired camera looks at its world origin along +z from distance_m, as
  // it does at the plane's centre. Built once and shared by every copy of
  // the scene (it is read-only). scene_name says which in reports.
  std::shared_ptr<const RaycastScene> raycast_scene;
  std::string scene_name;
  RaycastOptions raycast;
  RenderOptions render;
  // The constant depth the frames report for features that assume one
  // (the paper: the desired depth).
  double constant_z = 0.2;
  // A measured depth map of the desired view (histvs/io/depth_map_file.hpp) that the
  // features get in place of the rendered one; empty: the rendered one.
  std::shared_ptr<const cv::Mat> desired_depth;

  // Throws InvalidArgument naming the first bad field.
  void validate() const;
};

struct Scenario {
  std::string name;
  std::string description;
  Scene scene;
  // The initial camera in the desired camera frame, c*Mc: metres and
  // theta-u radians (docs/derivation.md [pose-error]).
  Vector6d init = Vector6d::Zero();
  Method method;
  StopRules stop;
  LoopOptions loop;
  // Occluder, lighting change and sensor noise on the current images.
  Perturbations perturb;
  // The robot that carries the camera (ideal by default), what the servo is
  // told of it, and what it is given of the camera and the depth.
  RobotSetup robot;
};

std::vector<std::string> scenarioNames();
// Throws InvalidArgument listing the known names when `name` is not one.
Scenario scenario(const std::string& name);

}  // namespace histvs::sim
