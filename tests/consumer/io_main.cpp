// Consumer of the installed file component (histvs::io), in C++17: a depth
// map written as a sensor would (16-bit PNG, millimetres, a hole), read
// back through readDepthMap and given to the servo in its exact depth mode.
#include <histvs/io/depth_map_file.hpp>
#include <histvs/opencv_interop.hpp>
#include <histvs/servo.hpp>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <string>

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: io_app FOLDER\n";
    return 2;
  }
  const int w = 320, h = 240;
  cv::Mat mm(h, w, CV_16UC1, cv::Scalar(800));
  mm.at<std::uint16_t>(10, 20) = 0;  // not measured
  const std::string path = std::string(argv[1]) + "/depth.png";
  if (!cv::imwrite(path, mm)) return 1;
  const cv::Mat z = histvs::io::readDepthMap(path, {}, w, h);
  std::cout << "depth at (20, 10) " << z.at<float>(10, 20) << " m, at (0, 0) " << z.at<float>(0, 0) << " m\n";
  if (std::abs(z.at<float>(0, 0) - 0.8f) > 1e-6f) return 1;

  cv::Mat desired(h, w, CV_8UC1), current(h, w, CV_8UC1);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      auto g = [&](double x) { return static_cast<std::uint8_t>(127 + 100 * std::sin(x / 9.0) * std::cos(v / 7.0)); };
      desired.at<std::uint8_t>(v, u) = g(u);
      current.at<std::uint8_t>(v, u) = g(u + 1);
    }
  histvs::Method m = histvs::method(histvs::kDefaultMethod);
  histvs::setDepthMode(m, histvs::DepthMode::exact);
  histvs::Servo servo(m, {386, 386, 160, 120}, w, h);
  servo.setDesired({histvs::greyView(desired), histvs::depthView(z), 0.8});
  const histvs::ServoStep step = servo.step({histvs::greyView(current), histvs::depthView(z), 0.8});
  std::cout << "velocity " << step.velocity.transpose() << "\n";
  try {
    histvs::io::readDepthMap(path, {}, w + 1, h);
    return 1;
  } catch (const histvs::InvalidArgument& e) {
    std::cout << "refused: " << e.what() << "\n";
  }
  if (!step.velocity.allFinite() || step.velocity.isZero()) return 1;
  std::cout << "histvs io consumer OK\n";
  return 0;
}
