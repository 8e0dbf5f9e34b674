#pragma once
// The depth files of ViSP's RGB-D sequences (visp-images-data's
// mbt-depth/Castle-simu/Depth/Depth_0001.bin, as ViSP's
// testGenericTrackerDepth reads them): little-endian uint32 height, uint32
// width, then height * width little-endian uint16 depths in raster order,
// 0 where nothing was measured, each unit 0.000030518 m (ViSP's
// depth_scale, 2^-15 m).
#include <string>

#include <opencv2/core/mat.hpp>

namespace histvs::sim {

constexpr double kVispDepthScale = 0.000030518;

// Whether the file is one: its header's size and the file's length agree.
bool isVispDepthFile(const std::string& path);

// The map as CV_32FC1 metres (scale metres per unit; 0 picks
// kVispDepthScale), 0 kept for "not measured". Throws InvalidArgument
// naming the file when it cannot be read, its header and length disagree,
// or its size is not expected_width x expected_height.
cv::Mat loadVispDepthFile(const std::string& path, double scale, int expected_width, int expected_height);

}  // namespace histvs::sim
