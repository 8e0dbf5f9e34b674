#pragma once
// The signed difference image of a servo run's report.
#include <opencv2/core/mat.hpp>

namespace histvs::cli {

// 128 + (I - I*) / 2, the usual way to show a signed difference in 8 bits.
cv::Mat differenceImage(const cv::Mat& current, const cv::Mat& desired);

}  // namespace histvs::cli
