#include "histvs_sim/conditions.hpp"

#include "histvs/error.hpp"

namespace histvs::sim {

namespace {

struct Condition {
  const char* name;
  const char* description;
  void (*apply)(Perturbations&);
};

void exposure(Perturbations& p) {
  p = Perturbations{};
  p.lighting.gain = 1.2;
  p.lighting.offset = -10;
  p.lighting.start_iteration = 10;
}

const Condition kConditions[] = {
    {"nominal", "no perturbation", [](Perturbations& p) { p = Perturbations{}; }},
    {"occlusion", "a textured occluder of 15% of the image slides in from the right edge from iteration 10 (6 px per "
                  "iteration, whole from iteration 31) and stays: the paper's experiment 4",
     [](Perturbations& p) {
       p = Perturbations{};
       p.occluder = paperOccluder();
     }},
    {"exposure", "from iteration 10: a global exposure change, gain 1.2 and offset -10 grey levels", exposure},
    {"lighting", "from iteration 10: gain 1.2, offset -10 grey levels and a 40-level gradient across the image",
     [](Perturbations& p) {
       exposure(p);
       p.lighting.ramp = 40;
     }},
    {"noise", "Gaussian sensor noise of 4 grey levels on every frame",
     [](Perturbations& p) {
       p = Perturbations{};
       p.noise.sigma = 4;
     }},
};

}  // namespace

std::vector<std::string> conditionNames() {
  std::vector<std::string> out;
  for (const Condition& c : kConditions) out.push_back(c.name);
  return out;
}

std::string describeConditions() {
  std::string s;
  for (const Condition& c : kConditions) s += std::string("  ") + c.name + ": " + c.description + "\n";
  return s;
}

void applyCondition(Scenario& s, const std::string& name) {
  for (const Condition& c : kConditions)
    if (name == c.name) {
      c.apply(s.perturb);
      return;
    }
  std::string known;
  for (const Condition& c : kConditions) {
    if (!known.empty()) known += ", ";
    known += c.name;
  }
  detail::fail("Unknown condition '", name, "'; known conditions: ", known, ".");
}

}  // namespace histvs::sim
