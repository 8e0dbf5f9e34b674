#pragma once
// The conditions a robustness study runs each method under (histvs study
// compare --conditions): what the world does to the current images while
// the servo runs (perturbation.hpp), the same for every method and draw.
#include <string>
#include <vector>

#include "histvs_sim/scenario.hpp"

namespace histvs::sim {

// nominal, occlusion, exposure, lighting, noise.
std::vector<std::string> conditionNames();
// One line per condition, for --help and the docs.
std::string describeConditions();
// Sets s.perturb for the condition; throws InvalidArgument on an unknown name.
void applyCondition(Scenario& s, const std::string& name);

}  // namespace histvs::sim
