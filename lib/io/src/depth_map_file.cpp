#include "histvs/io/depth_map_file.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <string_view>

#include "histvs/error.hpp"

namespace histvs::io {

namespace {

// Metres per stored unit: above a kilometre, no sensor's depth is meant (and
// 16-bit units times 1e300 are all infinite in float).
constexpr double kMaxDepthScale = 1000;

std::string extensionOf(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

std::string readBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) detail::fail("Depth map '", path, "' cannot be opened.");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

cv::Mat loadImage(const std::string& path, double scale) {
  // Only PNG and TIFF reach OpenCV's decoders, by their leading bytes: some
  // of Debian's decoders abort on malformed files of other formats.
  std::ifstream in(path, std::ios::binary);
  char head[4] = {};
  in.read(head, 4);
  const std::string_view h(head, static_cast<std::size_t>(in.gcount()));
  if (!(h == "\x89PNG" || h == std::string_view("II*\0", 4) || h == std::string_view("MM\0*", 4)))
    detail::fail("Depth map '", path, "' is not a PNG or TIFF file.");
  cv::Mat m;
  try {
    m = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    detail::fail("Depth map '", path, "' could not be decoded: ", e.what());
  }
  if (m.empty()) detail::fail("Depth map '", path, "' is not a readable image.");
  if (m.depth() != CV_16U)
    detail::fail("Depth map '", path,
                 "' is not a 16-bit image; depth images store 16-bit units (--depth-scale "
                 "metres each).");
  cv::Mat out;
  m.convertTo(out, CV_32F, scale);
  return out;
}

cv::Mat loadRaw(const std::string& path, double scale, int width, int height) {
  static_assert(std::endian::native == std::endian::little, "raw depth maps are read as little-endian float32");
  const std::string bytes = readBytes(path);
  const std::size_t want = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * sizeof(float);
  if (bytes.size() != want)
    detail::fail("Depth map '", path, "' holds ", bytes.size(), " bytes; a ", width, " x ", height,
                 " float32 map holds ", want, ".");
  cv::Mat m(height, width, CV_32FC1);
  std::memcpy(m.data, bytes.data(), want);
  if (scale != 1)
    for (int v = 0; v < m.rows; ++v)
      for (int u = 0; u < m.cols; ++u) {
        float& z = m.at<float>(v, u);
        const double scaled = z * scale;
        if (std::isfinite(z) && !(scaled <= std::numeric_limits<float>::max()))
          detail::fail("Depth map '", path, "': the depth at pixel (", u, ", ", v, ") is ", z, " units, ", scaled,
                       " m at the scale ", scale, ": beyond float's range.");
        z = static_cast<float>(scaled);
      }
  return m;
}

}  // namespace

cv::Mat readDepthMap(const std::string& path, const DepthMapFormat& f, int expected_width, int expected_height) {
  if (path.empty()) detail::fail("The depth map file name is empty.");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    detail::fail("Depth map '", path, "' does not exist or is not a file.");
  if (!(std::isfinite(f.scale) && f.scale >= 0 && f.scale <= kMaxDepthScale))
    detail::fail("The depth scale (--depth-scale) must be positive metres per stored unit, at most ", kMaxDepthScale,
                 ", got ", f.scale, ".");
  if (f.width < 0 || f.height < 0 || (f.width == 0) != (f.height == 0))
    detail::fail("The raw depth map size must be two positive integers, got ", f.width, " x ", f.height, ".");
  const std::string ext = extensionOf(path);
  cv::Mat m;
  if (ext == ".png" || ext == ".tif" || ext == ".tiff") {
    m = loadImage(path, f.scale > 0 ? f.scale : 0.001);
  } else if (ext == ".raw" || ext == ".f32" || ext == ".bin") {
    m = loadRaw(path, f.scale > 0 ? f.scale : 1.0, f.width > 0 ? f.width : expected_width,
                f.height > 0 ? f.height : expected_height);
  } else {
    detail::fail("Depth map '", path, "' has extension '", ext,
                 "'; expected .png, .tif or .tiff (16-bit) or .raw, .f32 or .bin (float32).");
  }
  if (m.cols != expected_width || m.rows != expected_height)
    detail::fail("Depth map '", path, "' is ", m.cols, " x ", m.rows, " but the images are ", expected_width, " x ",
                 expected_height, ".");
  long usable = 0;
  for (int v = 0; v < m.rows; ++v)
    for (int u = 0; u < m.cols; ++u) {
      const float z = m.at<float>(v, u);
      if (std::isnan(z) || z < 0)
        detail::fail("Depth map '", path, "': the depth at pixel (", u, ", ", v, ") is ", z,
                     "; depths must be positive, 0 (not measured) or +inf (nothing there).");
      if (z > 0 && std::isfinite(z)) ++usable;
    }
  // Without one measured depth, every pixel reads as a hole or as nothing
  // there, and the interaction matrices would rest on no depth at all.
  if (usable == 0)
    detail::fail("Depth map '", path, "' has no usable depth: all its ", m.total(),
                 " pixels are 0 (not measured) or +inf (nothing there).");
  return m;
}

}  // namespace histvs::io
