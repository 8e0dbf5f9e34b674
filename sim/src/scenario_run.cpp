#include "histvs_sim/scenario_run.hpp"

#include "histvs/error.hpp"
#include "histvs/opencv_interop.hpp"
#include "histvs/preprocessed_servo_feature.hpp"
#include "histvs_sim/simulated_plant.hpp"
#include "histvs_sim/texture.hpp"

namespace histvs::sim {

std::unique_ptr<ServoFeature> makeFeature(const Scenario& s) {
  // Every stage sees the images through the same normalisation; the coarse
  // stage blurs them as well.
  auto preprocessed = [&](std::unique_ptr<ServoFeature> f, double sigma) -> std::unique_ptr<ServoFeature> {
    const Preprocessing p{sigma, s.normalize_intensity};
    if (!p.any()) return f;
    return std::make_unique<PreprocessedServoFeature>(std::move(f), p, s.width, s.height);
  };
  auto photometric = [&] {
    return preprocessed(std::make_unique<PhotometricServoFeature>(s.photometric, s.camera, s.width, s.height), 0);
  };
  auto histogram = [&](double sigma) {
    return preprocessed(std::make_unique<HistogramServoFeature>(s.histogram, s.camera, s.width, s.height), sigma);
  };
  if (s.feature == FeatureKind::photometric) return photometric();
  std::vector<std::unique_ptr<ServoFeature>> stages;
  if (s.coarse_sigma > 0) stages.push_back(histogram(s.coarse_sigma));
  stages.push_back(histogram(0));
  if (s.finish == FinishKind::photometric) stages.push_back(photometric());
  if (stages.size() == 1) return std::move(stages.front());
  return std::make_unique<StagedServoFeature>(std::move(stages), s.switch_rule);
}

std::unique_ptr<SceneRenderer> makeRenderer(const Scenario& s, std::string& label) {
  if (s.raycast_scene) {
    label = s.scene_name.empty() ? "raycast scene" : s.scene_name;
    return std::make_unique<RaycastRenderer>(s.raycast_scene, s.raycast);
  }
  PlanarScene scene;
  if (s.texture_path.empty()) {
    label = defaultTexturePath().empty() ? "procedural" : defaultTexturePath();
    scene.texture = defaultTexture();
  } else {
    label = s.texture_path;
    scene.texture = loadTexture(s.texture_path);
  }
  scene.width_m = s.plane_width_m;
  scene.height_m = s.plane_height_m;
  return std::make_unique<PlanarRenderer>(std::move(scene), s.render);
}

ScenarioRun runScenario(const Scenario& s, const ProgressCallback& progress) {
  ScenarioRun run;
  if (!(std::isfinite(s.distance_m) && s.distance_m > 0))
    detail::fail("The desired distance must be finite and positive, got ", s.distance_m, " m.");
  Vector6d desired;
  desired << 0, 0, s.distance_m, 0, 0, 0;
  const Pose cdMo = poseFromVector(desired);
  SimulatedPlant plant(makeRenderer(s, run.texture), s.camera, s.width, s.height, cdMo, poseFromVector(s.init),
                       s.constant_z);
  plant.setPerturbations(s.perturb);
  std::unique_ptr<ServoFeature> feature = makeFeature(s);
  run.feature = feature->describe();

  // The plant reuses its render buffer: the desired frame is copied out.
  const Rendering& rd = plant.renderAt(cdMo);
  // Pixels that see nothing show a uniform background and carry no motion
  // of their own (docs/derivation.md [no-surface-depth]); a view that is
  // mostly background leaves too little texture to servo on.
  const long pixels = static_cast<long>(s.width) * s.height;
  if (rd.uncovered * 4 > pixels * 3)
    detail::fail("The desired view sees too little of the scene: ", rd.uncovered, " of ", pixels,
                 " pixels see no surface, more than three quarters; enlarge the scene or move the camera closer.");
  run.desired = rd.image.clone();
  const cv::Mat desired_depth = s.desired_depth ? *s.desired_depth : rd.depth.clone();
  if (desired_depth.cols != s.width || desired_depth.rows != s.height || desired_depth.type() != CV_32FC1)
    detail::fail("The desired depth map is ", desired_depth.cols, " x ", desired_depth.rows,
                 " (float metres expected) but the images are ", s.width, " x ", s.height, ".");
  feature->setDesired(Frame{greyView(run.desired), depthView(desired_depth), s.constant_z});
  run.initial = plant.renderAt(plant.cMo()).image.clone();
  run.summary = runServo(plant, *feature, s.servo, progress);
  run.feature = feature->describe();
  // The last frame the feature saw, perturbations included, at the final pose.
  run.final_image = plant.last().image.clone();
  return run;
}

}  // namespace histvs::sim
