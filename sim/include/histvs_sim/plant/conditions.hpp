#pragma once
// The conditions a robustness study runs each method under (histvs study
// compare --conditions, histvs servo --condition): what the world does to
// the current images while the servo runs (perturbation.hpp), the same for
// every method and draw. Conditions that perturb different parts (the
// occluder, the lighting, the sensor noise, the light source, the motion)
// combine: "occlusion+lighting", "noise+specular".
#include <string>
#include <vector>

#include "histvs_sim/scenarios/scenario.hpp"

namespace histvs::sim {

// nominal, occlusion, exposure, lighting, noise, ring-light, specular,
// shadow, blur.
std::vector<std::string> conditionNames();
// Every condition, then every pair that combines ("occlusion+exposure", ...):
// what --conditions pairs expands to.
std::vector<std::string> conditionPairs();
// The list a study runs: "pairs" expands to conditionPairs(), every name
// is made canonical; throws InvalidArgument on a bad name.
std::vector<std::string> expandConditions(const std::vector<std::string>& names);
// One line per condition, for --help and the docs.
std::string describeConditions();
// The name with its parts in the table's order ("lighting+occlusion" ->
// "occlusion+lighting"), so that a study lists each combination once;
// throws InvalidArgument as applyCondition does.
std::string canonicalCondition(const std::string& name);
// Sets s.perturb for the condition or combination (replacing what it held),
// sized to s's scene and period (shadow, blur);
// throws InvalidArgument on an unknown name, a part named twice, nominal
// combined, or two parts that set the same perturbation.
void applyCondition(Scenario& s, const std::string& name);

}  // namespace histvs::sim
