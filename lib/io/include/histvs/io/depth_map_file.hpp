#pragma once
// Depth maps from an RGB-D sensor or another program, for the servo's depth
// (a DepthView of the map: histvs/opencv_interop.hpp): a 16-bit
// single-channel PNG or TIFF (millimetres by default, 0 where the sensor
// measured nothing), or raw little-endian float32 values in raster order
// (metres by default; +inf for "nothing there"). docs/derivation.md
// section 12 says what holes and empty pixels become.
#include <string>

#include <opencv2/core/mat.hpp>

namespace histvs::io {

struct DepthMapFormat {
  // Metres per stored unit, at most 1000; 0 picks the default: 0.001
  // (millimetres) for 16-bit images, 1 for raw float32.
  double scale = 0;
  // Raw float32 only: the map's size; 0 x 0 takes the expected size.
  int width = 0, height = 0;
};

// Reads `path` (.png, .tif, .tiff: a 16-bit image; .raw, .f32, .bin: float32)
// into a CV_32FC1 map in metres of expected_width x expected_height. Throws
// InvalidArgument naming the file when it cannot be read, is not of its
// kind, has the wrong size, holds a NaN or negative depth (with the pixel
// and its value) or a depth the scale takes beyond float's range, or holds
// no usable depth at all (every pixel 0 or +inf).
cv::Mat readDepthMap(const std::string& path, const DepthMapFormat& format, int expected_width,
                     int expected_height);

}  // namespace histvs::io
