#pragma once
// Output files appear whole or not at all: written to a temporary file in
// the same directory, then renamed over the target (atomic on POSIX), so an
// interrupted run never leaves a truncated report.
#include <opencv2/core/mat.hpp>
#include <string>
#include <string_view>

namespace histvs::sim {

// Throws std::runtime_error naming the path when the file cannot be written.
void writeFileAtomic(const std::string& path, std::string_view contents);
// PNG (or any format OpenCV encodes, from the extension).
void writeImageAtomic(const std::string& path, const cv::Mat& image);

}  // namespace histvs::sim
