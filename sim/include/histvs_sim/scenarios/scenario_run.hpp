#pragma once
// One closed-loop run of a scenario in the simulator: build the scene and
// the servo, take the desired frame, servo, keep the images.
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>

#include "histvs_sim/scenarios/scenario.hpp"

namespace histvs::sim {

struct ScenarioRun {
  ServoSummary summary;
  cv::Mat desired, initial, final_image;  // final_image: the last observed frame, as the servo saw it
  nlohmann::json servo;  // histvs::toJson(Servo) at the end of the run
  std::string texture;   // the texture actually used (a path or "procedural")
  double travel_m = 0;   // the camera centre's path length (SimulatedPlant::travel)
  double reach_m = 0;    // its farthest from the start (SimulatedPlant::reach)
};

// The renderer of a scene; `label` receives the texture path, the word
// "procedural", or the ray-cast scene's name.
std::unique_ptr<SceneRenderer> makeRenderer(const Scene& s, std::string& label);
// Called with every frame the servo observes, in order (its views valid
// until the call returns).
using FrameObserver = std::function<void(const Frame&)>;

// Throws InvalidArgument on a bad scenario, or when the desired view is not
// fully covered by the scene.
ScenarioRun runScenario(const Scenario& s, const ProgressCallback& progress = {}, const FrameObserver& observe = {});

// What runScenario does before its first iteration, with the same
// exceptions: the scene, the plant at the initial pose and the servo built,
// the desired view rendered and set; nothing moves (--dry-run). Returns the
// texture used, as ScenarioRun::texture.
std::string checkScenario(const Scenario& s);

}  // namespace histvs::sim
