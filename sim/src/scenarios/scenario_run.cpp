#include "histvs_sim/scenarios/scenario_run.hpp"

#include "histvs/error.hpp"
#include "histvs/opencv_interop.hpp"
#include "histvs/report.hpp"
#include "histvs_sim/plant/simulated_plant.hpp"
#include "histvs_sim/render/texture.hpp"

namespace histvs::sim {

std::unique_ptr<SceneRenderer> makeRenderer(const Scene& s, std::string& label) {
  if (s.raycast_scene) {
    label = s.scene_name.empty() ? "raycast scene" : s.scene_name;
    RaycastOptions o = s.raycast;
    o.colour = o.colour || s.colour;
    return std::make_unique<RaycastRenderer>(s.raycast_scene, o);
  }
  PlanarScene scene;
  if (s.colour) {
    const std::string klimt = defaultColourTexturePath();
    label = !s.texture_path.empty() ? s.texture_path : klimt.empty() ? "procedural colour" : klimt;
    scene.colour = s.texture_path.empty() ? defaultColourTexture() : loadColourTexture(s.texture_path);
    lumaOf(scene.colour, scene.texture);
  } else if (s.texture_path.empty()) {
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

namespace {

// A plant that shows each frame it hands the loop to an observer.
class ObservedPlant : public Plant {
 public:
  ObservedPlant(Plant& plant, const FrameObserver& observe) : plant_(plant), observe_(observe) {}
  Frame observe() override {
    const Frame f = plant_.observe();
    observe_(f);
    return f;
  }
  void actuate(const Vector6d& v, double dt) override { plant_.actuate(v, dt); }
  std::optional<PoseError> poseError() const override { return plant_.poseError(); }

 private:
  Plant& plant_;
  const FrameObserver& observe_;
};

// What a run does before its first iteration, where it refuses what it
// refuses before anything moves: the plant at the initial pose, the servo
// with its desired frame. Then `loop(plant, servo)`.
template <class Loop>
void setUp(const Scenario& s, ScenarioRun& run, Loop&& loop) {
  const Scene& sc = s.scene;
  sc.validate();
  Vector6d desired;
  desired << 0, 0, sc.distance_m, 0, 0, 0;
  const Pose cdMo = poseFromVector(desired);
  s.robot.validate();
  // The renderer sees with the true camera; the servo and the frames' constant
  // depth carry what the servo believes.
  const double z = s.robot.calibration.believedDepth(sc.constant_z);
  SimulatedPlant plant(makeRenderer(sc, run.texture), sc.camera, sc.width, sc.height, cdMo, poseFromVector(s.init), z);
  plant.setPerturbations(s.perturb);
  plant.setRobot(s.robot.robot);
  Servo servo(s.method, s.robot.calibration.believedCamera(sc.camera), sc.width, sc.height, s.stop,
              s.robot.servoModel(s.loop.dt));

  // The plant reuses its render buffer: the desired frame is copied out.
  const Rendering& rd = plant.renderAt(cdMo);
  // Pixels that see nothing show a uniform background and carry no motion
  // of their own (docs/derivation.md [no-surface-depth]); a view that is
  // mostly background leaves too little texture to servo on.
  const long pixels = static_cast<long>(sc.width) * sc.height;
  if (rd.uncovered * 4 > pixels * 3)
    detail::fail("The desired view sees too little of the scene: ", rd.uncovered, " of ", pixels,
                 " pixels see no surface, more than three quarters; enlarge the scene or move the camera closer.");
  run.desired = rd.image.clone();
  std::array<cv::Mat, 3> desired_colour;
  for (std::size_t c = 0; c < 3; ++c)
    if (!rd.colour[c].empty()) desired_colour[c] = rd.colour[c].clone();
  const cv::Mat desired_depth = sc.desired_depth ? *sc.desired_depth : rd.depth.clone();
  if (desired_depth.cols != sc.width || desired_depth.rows != sc.height || desired_depth.type() != CV_32FC1)
    detail::fail("The desired depth map is ", desired_depth.cols, " x ", desired_depth.rows,
                 " (float metres expected) but the images are ", sc.width, " x ", sc.height, ".");
  Frame desired_frame{greyView(run.desired), depthView(desired_depth), z};
  if (!desired_colour[0].empty())
    for (std::size_t c = 0; c < 3; ++c) desired_frame.colour[c] = greyView(desired_colour[c]);
  servo.setDesired(desired_frame);
  run.initial = plant.renderAt(plant.cMo()).image.clone();
  loop(plant, servo);
}

}  // namespace

std::string checkScenario(const Scenario& s) {
  ScenarioRun run;
  setUp(s, run, [](SimulatedPlant&, Servo&) {});
  return run.texture;
}

ScenarioRun runScenario(const Scenario& s, const ProgressCallback& progress, const FrameObserver& observe) {
  ScenarioRun run;
  setUp(s, run, [&](SimulatedPlant& plant, Servo& servo) {
    if (observe) {
      ObservedPlant observed(plant, observe);
      run.summary = runServo(observed, servo, s.loop, progress);
    } else {
      run.summary = runServo(plant, servo, s.loop, progress);
    }
    run.servo = toJson(servo);
    run.travel_m = plant.travel();
    run.reach_m = plant.reach();
    // The last frame the servo saw, perturbations included, at the final pose.
    run.final_image = plant.last().image.clone();
  });
  return run;
}

}  // namespace histvs::sim
