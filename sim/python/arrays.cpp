// OpenCV images in and out of NumPy: the renderers draw into arrays
// through cv::Mat headers on their memory.
#include <cstdint>
#include <vector>

#include "sim_bindings.hpp"

namespace histvs::python {

ArrayMat newImage(int width, int height, int cv_type) {
  const std::vector<py::ssize_t> shape{height, width};
  py::array a;
  if (cv_type == CV_8UC1)
    a = py::array_t<std::uint8_t>(shape);
  else if (cv_type == CV_32FC1)
    a = py::array_t<float>(shape);
  else
    a = py::array_t<std::int32_t>(shape);
  return {a, cv::Mat(height, width, cv_type, a.mutable_data())};
}

py::array matToArray(const cv::Mat& m) {
  ArrayMat out = newImage(m.cols, m.rows, m.type());
  m.copyTo(out.mat);
  return out.array;
}

}  // namespace histvs::python
