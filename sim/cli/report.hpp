#pragma once
// The servo run's report: summary.json, trajectory.csv and the images.
#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>
#include <string>

#include "histvs/servo_loop.hpp"

namespace histvs::cli {

nlohmann::json summaryJson(const ServoSummary& s);
std::string trajectoryCsv(const ServoSummary& s);
// 128 + (I - I*) / 2, the usual way to show a signed difference in 8 bits.
cv::Mat differenceImage(const cv::Mat& current, const cv::Mat& desired);

}  // namespace histvs::cli
