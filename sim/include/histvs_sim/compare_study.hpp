#pragma once
// histvs study compare: servo methods side by side from the same random
// initial offsets (translation uniform in a ball, rotation uniform in angle
// up to a bound about a uniformly random axis), on one scenario's scene.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "histvs_sim/scenario.hpp"
#include "histvs_sim/study_runner.hpp"

namespace histvs::sim {

struct CompareOptions {
  std::string scenario = "visp-photometric";
  int draws = 50;
  unsigned long long seed = 1;
  double max_translation_m = 0.05;
  double max_rotation_deg = 5.0;
  std::vector<std::string> methods;  // empty: every method
  int max_iterations = 1000;

  void validate() const;
};

// photometric, paper, bins-spline, bins-kernel, kernel-photometric, kernel-photometric-adaptive.
std::vector<std::string> compareMethods();
// What each method means, one line each (for --help and the docs).
std::string describeMethods();

// The scenario with method `name` applied; throws InvalidArgument on an unknown name.
Scenario applyMethod(Scenario s, const std::string& name);

// The initial offset of draw `index` (c*Mc: metres, theta-u radians).
Vector6d drawOffset(unsigned long long seed, int index, double max_translation_m, double max_rotation_deg);

std::vector<StudyJob> compareJobs(const CompareOptions& o);
// Per method: draws, success (below 1 mm and 0.1 deg), precise (below 0.1 mm
// and 0.01 deg), their rates and the median iterations of the successes.
nlohmann::json compareSummary(const std::vector<StudyRow>& rows, const CompareOptions& o);

}  // namespace histvs::sim
