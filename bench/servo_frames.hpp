#pragma once
// The frames a closed-loop servo run saw, in order: a benchmark replays them
// to measure what depends on how frames follow one another (the robust
// photometric pass's carried scale, docs/derivation.md [robust-scale-check]).
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "histvs/camera.hpp"

namespace histvs::bench {

struct ServoFrames {
  cv::Mat desired;
  std::vector<cv::Mat> frames;  // every frame the servo observed, perturbations included
  CameraParameters camera;
  double constant_z = 0;
};

// The run of a preset scenario (histvs_sim/scenarios/scenario.hpp), cached per name.
const ServoFrames& servoFrames(const std::string& scenario);

}  // namespace histvs::bench
