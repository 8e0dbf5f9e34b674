#pragma once
// Views of OpenCV matrices without a copy. Header-only: include it only in
// code that already links OpenCV; the library itself does not need it.
#include <opencv2/core/mat.hpp>

#include "histvs/error.hpp"
#include "histvs/image_view.hpp"

namespace histvs {

inline GreyView greyView(const cv::Mat& m) {
  if (m.type() != CV_8UC1) detail::fail("greyView needs an 8-bit single-channel image (CV_8UC1), got type ", m.type(), ".");
  return GreyView(m.ptr<std::uint8_t>(), m.cols, m.rows, static_cast<std::ptrdiff_t>(m.step1()));
}

inline DepthView depthView(const cv::Mat& m) {
  if (m.type() != CV_32FC1) detail::fail("depthView needs a 32-bit float single-channel image (CV_32FC1), got type ", m.type(), ".");
  return DepthView(m.ptr<float>(), m.cols, m.rows, static_cast<std::ptrdiff_t>(m.step1()));
}

}  // namespace histvs
