#include "servo_frames.hpp"

#include <map>

#include "histvs/opencv_interop.hpp"
#include "histvs/servo.hpp"
#include "histvs/servo_loop.hpp"
#include "histvs_sim/scenario.hpp"
#include "histvs_sim/scenario_run.hpp"
#include "histvs_sim/simulated_plant.hpp"

namespace histvs::bench {

namespace {

// The simulator's plant, keeping a copy of every frame it hands the loop.
class RecordingPlant : public Plant {
 public:
  RecordingPlant(sim::SimulatedPlant& plant, std::vector<cv::Mat>& frames) : plant_(plant), frames_(frames) {}
  Frame observe() override {
    const Frame f = plant_.observe();
    const cv::Mat view(f.image.height, f.image.width, CV_8UC1, const_cast<std::uint8_t*>(f.image.data),
                       static_cast<std::size_t>(f.image.stride));
    frames_.push_back(view.clone());
    return f;
  }
  void actuate(const Vector6d& v, double dt) override { plant_.actuate(v, dt); }
  std::optional<PoseError> poseError() const override { return plant_.poseError(); }

 private:
  sim::SimulatedPlant& plant_;
  std::vector<cv::Mat>& frames_;
};

ServoFrames record(const std::string& name) {
  const sim::Scenario s = sim::scenario(name);
  const sim::Scene& sc = s.scene;
  Vector6d desired;
  desired << 0, 0, sc.distance_m, 0, 0, 0;
  const Pose cdMo = poseFromVector(desired);
  std::string texture;
  sim::SimulatedPlant plant(sim::makeRenderer(sc, texture), sc.camera, sc.width, sc.height, cdMo,
                            poseFromVector(s.init), sc.constant_z);
  plant.setPerturbations(s.perturb);
  ServoFrames out;
  out.desired = plant.renderAt(cdMo).image.clone();
  out.camera = sc.camera;
  out.constant_z = sc.constant_z;
  const cv::Mat depth = plant.last().depth.clone();
  Servo servo(s.method, sc.camera, sc.width, sc.height, s.stop);
  servo.setDesired({greyView(out.desired), depthView(depth), sc.constant_z});
  RecordingPlant recording(plant, out.frames);
  runServo(recording, servo, s.loop);
  return out;
}

}  // namespace

const ServoFrames& servoFrames(const std::string& scenario) {
  static std::map<std::string, ServoFrames> cache;
  auto it = cache.find(scenario);
  if (it == cache.end()) it = cache.emplace(scenario, record(scenario)).first;
  return it->second;
}

}  // namespace histvs::bench
