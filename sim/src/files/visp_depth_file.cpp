#include "histvs_sim/files/visp_depth_file.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "histvs/error.hpp"

namespace histvs::sim {

namespace {

static_assert(std::endian::native == std::endian::little, "ViSP's depth files are read as little-endian");

struct Header {
  std::uint32_t height = 0, width = 0;
};

bool readHeader(const std::string& path, Header& h, std::uintmax_t& size) {
  std::error_code ec;
  size = std::filesystem::file_size(path, ec);
  if (ec) return false;
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(&h.height), 4);
  in.read(reinterpret_cast<char*>(&h.width), 4);
  return static_cast<bool>(in);
}

bool consistent(const Header& h, std::uintmax_t size) {
  return h.width > 0 && h.height > 0 && h.width <= 65536 && h.height <= 65536 &&
         size == 8 + 2ull * h.width * h.height;
}

}  // namespace

bool isVispDepthFile(const std::string& path) {
  Header h;
  std::uintmax_t size = 0;
  return readHeader(path, h, size) && consistent(h, size);
}

cv::Mat loadVispDepthFile(const std::string& path, double scale, int expected_width, int expected_height) {
  if (!(std::isfinite(scale) && scale >= 0))
    detail::fail("The depth scale must be finite and positive (metres per unit), got ", scale, ".");
  Header h;
  std::uintmax_t size = 0;
  if (!readHeader(path, h, size)) detail::fail("Depth map '", path, "' cannot be read.");
  if (!consistent(h, size))
    detail::fail("Depth map '", path, "' is not one of ViSP's depth files: its header says ", h.width, " x ", h.height,
                 " and it holds ", size, " bytes (8 + 2 per pixel expected).");
  if (static_cast<int>(h.width) != expected_width || static_cast<int>(h.height) != expected_height)
    detail::fail("Depth map '", path, "' is ", h.width, " x ", h.height, " but the images are ", expected_width, " x ",
                 expected_height, ".");
  std::ifstream in(path, std::ios::binary);
  in.seekg(8);
  std::vector<std::uint16_t> units(static_cast<std::size_t>(h.width) * h.height);
  in.read(reinterpret_cast<char*>(units.data()), static_cast<std::streamsize>(units.size() * 2));
  if (!in) detail::fail("Depth map '", path, "' could not be read to its end.");
  cv::Mat m(static_cast<int>(h.height), static_cast<int>(h.width), CV_32FC1);
  const double s = scale > 0 ? scale : kVispDepthScale;
  float* out = m.ptr<float>();
  for (std::size_t i = 0; i < units.size(); ++i) out[i] = static_cast<float>(units[i] * s);
  return m;
}

}  // namespace histvs::sim
