#pragma once
// Named closed-loop set-ups (presets): scene, camera, initial offset,
// feature and law. The CLI starts from one and overrides what it is told.
#include <memory>
#include <string>
#include <vector>

#include "histvs/histogram_servo_feature.hpp"
#include "histvs/photometric_servo_feature.hpp"
#include "histvs/servo_loop.hpp"
#include "histvs/staged_servo_feature.hpp"
#include "histvs_sim/perturbation.hpp"
#include "histvs_sim/planar_renderer.hpp"
#include "histvs_sim/raycast/raycast_renderer.hpp"

namespace histvs::sim {

enum class FeatureKind { histogram, photometric };
// The finishing stage after a histogram feature (none: the histogram law to the end).
enum class FinishKind { none, photometric };

struct Scenario {
  std::string name;
  std::string description;
  CameraParameters camera;
  int width = 320, height = 240;
  // The plane, the texture stretched over it (empty path: the default
  // texture), and the desired camera: fronto-parallel at `distance`.
  double plane_width_m = 0.36, plane_height_m = 0.258;
  std::string texture_path;
  double distance_m = 0.2;
  // A ray-cast scene (raycast/raycast_scene.hpp) in place of the plane: the
  // desired camera looks at its world origin along +z from distance_m, as
  // it does at the plane's centre. Built once and shared by every copy of
  // the scenario (it is read-only). scene_name says which in reports.
  std::shared_ptr<const RaycastScene> raycast_scene;
  std::string scene_name;
  RaycastOptions raycast;
  // The initial camera in the desired camera frame, c*Mc: metres and
  // theta-u radians (MATH.md s.1).
  Vector6d init = Vector6d::Zero();
  // The constant depth the features assume (the paper: the desired depth).
  double constant_z = 0.2;
  FeatureKind feature = FeatureKind::histogram;
  HistogramServoOptions histogram;
  PhotometricServoOptions photometric;
  FinishKind finish = FinishKind::none;
  // Coarse-to-fine (the paper's s. IV-5): a first stage on Gaussian-prefiltered
  // images of this sigma (pixels; 0: none) before the histogram stage.
  double coarse_sigma = 0;
  // Every stage sees intensity-normalised images (preprocessed_servo_feature.hpp):
  // invariance to a global change of exposure.
  bool normalize_intensity = false;
  SwitchRule switch_rule;
  ServoOptions servo;
  RenderOptions render;
  // Occluder, lighting change and sensor noise on the current images.
  Perturbations perturb;
  // A measured depth map of the desired view (depth_map_io.hpp) that the
  // features get in place of the rendered one; empty: the rendered one.
  std::shared_ptr<const cv::Mat> desired_depth;
};

std::vector<std::string> scenarioNames();
// Throws InvalidArgument listing the known names when `name` is not one.
Scenario scenario(const std::string& name);
std::string toString(FeatureKind f);
std::string toString(FinishKind f);

}  // namespace histvs::sim
