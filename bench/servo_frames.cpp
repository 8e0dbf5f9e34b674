#include "servo_frames.hpp"

#include <map>

#include "histvs_sim/scenarios/scenario.hpp"
#include "histvs_sim/scenarios/scenario_run.hpp"

namespace histvs::bench {

namespace {

ServoFrames record(const std::string& name) {
  const sim::Scenario s = sim::scenario(name);
  ServoFrames out;
  const sim::ScenarioRun run = sim::runScenario(s, {}, [&](const Frame& f) {
    const cv::Mat view(f.image.height, f.image.width, CV_8UC1, const_cast<std::uint8_t*>(f.image.data),
                       static_cast<std::size_t>(f.image.stride));
    out.frames.push_back(view.clone());
  });
  out.desired = run.desired;
  out.camera = s.scene.camera;
  out.constant_z = s.scene.constant_z;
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
