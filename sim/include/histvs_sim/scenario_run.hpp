#pragma once
// One closed-loop run of a scenario in the planar simulator: build the
// scene and the feature, take the desired frame, servo, keep the images.
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>

#include "histvs_sim/scenario.hpp"

namespace histvs::sim {

struct ScenarioRun {
  ServoSummary summary;
  cv::Mat desired, initial, final_image;  // final_image: the last observed frame, as the feature saw it
  nlohmann::json feature;  // the feature's describe()
  std::string texture;     // the texture actually used (a path or "procedural")
};

// The renderer of a scenario's scene; `label` receives the texture path, the
// word "procedural", or the ray-cast scene's name.
std::unique_ptr<SceneRenderer> makeRenderer(const Scenario& s, std::string& label);
// The feature a scenario asks for.
std::unique_ptr<ServoFeature> makeFeature(const Scenario& s);
// Throws InvalidArgument on a bad scenario, or when the desired view is not
// fully covered by the plane.
ScenarioRun runScenario(const Scenario& s, const ProgressCallback& progress = {});

}  // namespace histvs::sim
