#pragma once
// histvs study compare: servo methods side by side from the same random
// initial cameras (draws.hpp: an offset in a ball, or a look-at draw), on
// one scenario's scene, under each condition (conditions.hpp) and at each
// offset scale.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "histvs_sim/scenarios/scenario.hpp"
#include "histvs_sim/scenarios/scene_overrides.hpp"
#include "histvs_sim/studies/draws.hpp"
#include "histvs_sim/studies/study_runner.hpp"

namespace histvs::sim {

struct CompareOptions {
  std::string scenario = "visp-photometric";
  int draws = 50;
  unsigned long long seed = 1;
  double max_translation_m = 0.05;
  double max_rotation_deg = 5.0;
  std::vector<std::string> methods;  // names of histvs/method.hpp; empty: defaultMethods(colour)
  // Methods of the user's own (histvs/method_file.hpp: --method-file), run
  // after the named ones under their own Method::name, which must differ
  // from every named method's and from each other's. When some are given
  // and `methods` is empty, only they run. study.json keeps them whole, so
  // a resumed study checks the methods, not the files' paths.
  std::vector<Method> custom_methods;
  int max_iterations = 1000;
  // Each run's StopRules::workspace_radius (metres; 0: no limit).
  double workspace_radius_m = 0;
  // Each run's StopRules::roll_search.tries (docs/derivation.md [roll-search]).
  int roll_search = RollSearchRule{}.tries;
  std::vector<std::string> conditions{"nominal"};
  // Each draw is repeated with its offset times each scale: the same
  // directions at several magnitudes.
  std::vector<double> scales{1.0};
  // How a draw perturbs the desired pose. "camera": the draw is c*Mc, the
  // camera rotating about its own centre (a 5 deg turn sweeps the view by
  // px tan 5 deg, 76 px on the ViSP example). "object": the draw perturbs
  // cMo, translation in the camera frame and rotation about the object's
  // origin, as ViSP's example builds its initial pose, so the plane's
  // centre stays near the optical axis: a much easier offset for the same
  // numbers (docs/robustness.md).
  std::string offset_frame = "camera";
  // "ball": the offsets above. "look-at": look-at draws (draws.hpp) about
  // the scenario's desired camera, max_translation_m and max_rotation_deg
  // unused, each scale multiplying the box and the look-at radius; the rows
  // record each draw's camera position, look-at point and roll.
  std::string draws_kind = "ball";
  double max_roll_deg = 0;  // look-at draws: roll uniform in [-max_roll_deg, max_roll_deg]
  // Every run with a colour camera (Scene::colour): the scenario's scene in
  // colour, the default texture the colour Klimt.
  bool colour = false;
  // The robot of every run, what its servo is told of it, and its
  // calibration errors (docs/real-robot.md); ideal by default.
  RobotSetup robot;
  // The user's scene in place of the scenario's, or parts of it: texture,
  // ray-cast scene, distance, plane size, camera, image size (what histvs
  // servo takes; scene_overrides.hpp).
  SceneOverrides overrides;

  void validate() const;
};

// The methods' names in the order their runs' ids go: `methods` (or, when
// it and custom_methods are both empty, defaultMethods(colour)), then
// custom_methods'.
std::vector<std::string> studyMethodNames(const CompareOptions& o);

// The methods a study runs when it names none: those that fit the camera,
// every method on a colour camera, and on a grey one those that do not read
// colour planes (histvs::needsColour).
std::vector<std::string> defaultMethods(bool colour);

// The study's definition as study.json holds it (what a resumed run or a
// merge checks it against), and back; fromJson throws InvalidArgument when
// a key is missing or has the wrong type.
nlohmann::json toJson(const CompareOptions& o);
CompareOptions compareOptionsFromJson(const nlohmann::json& j);

// The initial c*Mc of a draw in the given offset frame, for a desired camera
// at distance_m in front of the scene.
Vector6d initialOffset(const Vector6d& draw, const std::string& offset_frame, double distance_m);

std::vector<StudyJob> compareJobs(const CompareOptions& o);
// Per method: draws, success (below 1 mm and 0.1 deg), precise (below 0.1 mm
// and 0.01 deg), their rates and the median iterations of the successes;
// the same per condition and scale under "by_condition".
nlohmann::json compareSummary(const std::vector<StudyRow>& rows, const CompareOptions& o);

}  // namespace histvs::sim
