#include "difference_image.hpp"

namespace histvs::cli {

cv::Mat differenceImage(const cv::Mat& current, const cv::Mat& desired) {
  cv::Mat d(current.size(), CV_8UC1);
  for (int v = 0; v < current.rows; ++v)
    for (int u = 0; u < current.cols; ++u)
      d.at<std::uint8_t>(v, u) =
          static_cast<std::uint8_t>(128 + (static_cast<int>(current.at<std::uint8_t>(v, u)) -
                                           static_cast<int>(desired.at<std::uint8_t>(v, u))) / 2);
  return d;
}

}  // namespace histvs::cli
