#include "histvs_sim/render/texture.hpp"

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string_view>

#include "histvs/error.hpp"

namespace histvs::sim {

std::string defaultTexturePath() {
  const char* candidates[] = {"/usr/share/visp-images-data/ViSP-images/Klimt/Klimt.pgm",
                              "/usr/share/visp-images-data/Klimt/Klimt.pgm"};
  if (const char* env = std::getenv("VISP_INPUT_IMAGE_PATH")) {
    const std::string p = std::string(env) + "/Klimt/Klimt.pgm";
    if (std::filesystem::exists(p)) return p;
  }
  for (const char* c : candidates)
    if (std::filesystem::exists(c)) return c;
  return {};
}

namespace {

// OpenCV picks a decoder by the file's leading bytes, and some decoders of
// Debian's build abort the process on a malformed file instead of throwing
// (GDCM on a truncated DICOM file, found by fuzz_image_loader). Only formats
// recognised here are handed to it.
void requireKnownImageFormat(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::array<char, 12> head{};
  in.read(head.data(), head.size());
  const std::string h(head.data(), static_cast<std::size_t>(in.gcount()));
  auto starts = [&](std::string_view p) { return h.size() >= p.size() && h.compare(0, p.size(), p) == 0; };
  const bool known = starts("\x89PNG") || starts("\xFF\xD8\xFF") || starts("BM") || starts("II*") ||
                     starts(std::string_view("MM\0*", 4)) || starts("#?RADIANCE") || starts("#?RGBE") ||
                     starts("Pf") || starts("PF") || (starts("RIFF") && h.size() >= 12 && h.compare(8, 4, "WEBP") == 0) ||
                     (h.size() >= 2 && h[0] == 'P' && h[1] >= '1' && h[1] <= '6') || starts("v/1\x01");
  if (!known)
    detail::fail("Texture file '", path,
                 "' is not an image format histvs reads (PNG, JPEG, PGM/PPM/PBM, BMP, TIFF, WebP, Radiance HDR, PFM, "
                 "OpenEXR).");
}

// Any decoded depth to 8 bits, channels kept: floating-point images (.hdr,
// .exr, .pfm) hold 0..1, 16-bit ones 0..65535; NaN becomes 0 and the rest is
// clamped to 0..255.
void toEightBit(cv::Mat& m) {
  if (m.depth() == CV_8U) return;
  const bool real = m.depth() == CV_32F || m.depth() == CV_64F;
  const double scale = real ? 255.0 : m.depth() == CV_16U ? 255.0 / 65535.0 : 1.0;
  cv::Mat f;
  m.convertTo(f, CV_32F, scale);
  cv::patchNaNs(f, 0.0);
  f = cv::min(cv::max(f, 0.0), 255.0);
  f.convertTo(m, CV_8U);
}

}  // namespace

cv::Mat loadTexture(const std::string& path) {
  if (path.empty()) detail::fail("The texture file name is empty.");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) detail::fail("Texture file '", path, "' does not exist or is not a file.");
  requireKnownImageFormat(path);
  cv::Mat m;
  try {
    m = cv::imread(path, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    detail::fail("Texture file '", path, "' could not be decoded: ", e.what());
  }
  if (m.empty()) detail::fail("Texture file '", path, "' is not a readable image.");
  // OpenCV ignores IMREAD_GRAYSCALE for some formats (Radiance .hdr comes
  // back as three float channels): bring whatever it returns to 8-bit grey.
  if (m.channels() == 3 || m.channels() == 4) {
    cv::Mat grey;
    cv::cvtColor(m, grey, m.channels() == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
    m = grey;
  }
  if (m.channels() != 1) detail::fail("Texture file '", path, "' has ", m.channels(), " channels; expected grey or colour.");
  toEightBit(m);
  if (m.cols < 2 || m.rows < 2) detail::fail("Texture file '", path, "' is only ", m.cols, " x ", m.rows, " pixels.");
  return m;
}

cv::Mat proceduralTexture(int width, int height, unsigned seed) {
  if (width < 2 || height < 2) detail::fail("Procedural texture size must be at least 2 x 2, got ", width, " x ", height, ".");
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  // Sinusoids from coarse to fine with 1/f amplitudes: texture at every scale
  // the histograms and gradients can see. Each is separable,
  // amp sin(kx u + ky v + phase) = cos(ky v + phase) amp sin(kx u) + sin(ky v + phase) amp cos(kx u),
  // so the sum is one product of a rows x 2n and a 2n x columns matrix.
  constexpr int kSinusoids = 48;
  cv::Mat rows(height, 2 * kSinusoids, CV_64F), columns(2 * kSinusoids, width, CV_64F);
  for (int n = 0; n < kSinusoids; ++n) {
    const double freq = 2.0 * std::pow(2.0, 5.0 * U(rng));  // cycles per image width
    const double ang = 2 * M_PI * U(rng), phase = 2 * M_PI * U(rng);
    const double kx = 2 * M_PI * freq * std::cos(ang) / width, ky = 2 * M_PI * freq * std::sin(ang) / width;
    const double amp = 1.0 / std::sqrt(freq);
    for (int v = 0; v < height; ++v) {
      rows.at<double>(v, 2 * n) = std::cos(ky * v + phase);
      rows.at<double>(v, 2 * n + 1) = std::sin(ky * v + phase);
    }
    for (int u = 0; u < width; ++u) {
      columns.at<double>(2 * n, u) = amp * std::sin(kx * u);
      columns.at<double>(2 * n + 1, u) = amp * std::cos(kx * u);
    }
  }
  cv::Mat f = rows * columns;
  cv::Mat out;
  cv::normalize(f, f, 8.0, 247.0, cv::NORM_MINMAX);
  f.convertTo(out, CV_8U);
  return out;
}

cv::Mat defaultTexture() {
  const std::string p = defaultTexturePath();
  return p.empty() ? proceduralTexture() : loadTexture(p);
}

std::string defaultColourTexturePath() {
  const std::string grey = defaultTexturePath();
  if (grey.empty()) return {};
  std::string p = grey.substr(0, grey.size() - 4) + ".ppm";
  return std::filesystem::exists(p) ? p : std::string();
}

ColourPlanes loadColourTexture(const std::string& path) {
  if (path.empty()) detail::fail("The texture file name is empty.");
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) detail::fail("Texture file '", path, "' does not exist or is not a file.");
  requireKnownImageFormat(path);
  cv::Mat m;
  try {
    m = cv::imread(path, cv::IMREAD_COLOR | cv::IMREAD_ANYDEPTH);
  } catch (const cv::Exception& e) {
    detail::fail("Texture file '", path, "' could not be decoded: ", e.what());
  }
  if (m.empty()) detail::fail("Texture file '", path, "' is not a readable image.");
  if (m.channels() == 1) cv::cvtColor(m, m, cv::COLOR_GRAY2BGR);
  if (m.channels() == 4) cv::cvtColor(m, m, cv::COLOR_BGRA2BGR);
  if (m.channels() != 3) detail::fail("Texture file '", path, "' has ", m.channels(), " channels; expected grey or colour.");
  toEightBit(m);
  if (m.cols < 2 || m.rows < 2) detail::fail("Texture file '", path, "' is only ", m.cols, " x ", m.rows, " pixels.");
  cv::Mat bgr[3];
  cv::split(m, bgr);
  return {bgr[2], bgr[1], bgr[0]};
}

ColourPlanes proceduralColourTexture(int width, int height, unsigned seed) {
  const cv::Mat base = proceduralTexture(width, height, seed);
  // Each tint field from 8..247 to -1..1.
  auto tint = [&](unsigned s) {
    cv::Mat t;
    proceduralTexture(width, height, s).convertTo(t, CV_64F, 2.0 / 239.0, -255.0 / 239.0);
    return t;
  };
  const cv::Mat red_green = tint(seed + 1), blue_yellow = tint(seed + 2);
  cv::Mat y;
  base.convertTo(y, CV_64F);
  ColourPlanes out;
  const cv::Mat r = y + 40 * red_green - 10 * blue_yellow, g = y - 40 * red_green - 10 * blue_yellow,
                b = y + 40 * blue_yellow;
  r.convertTo(out[0], CV_8U);
  g.convertTo(out[1], CV_8U);
  b.convertTo(out[2], CV_8U);
  return out;
}

ColourPlanes defaultColourTexture() {
  const std::string p = defaultColourTexturePath();
  return p.empty() ? proceduralColourTexture() : loadColourTexture(p);
}

void lumaOf(const ColourPlanes& planes, cv::Mat& out) {
  for (const cv::Mat& p : planes)
    if (p.type() != CV_8UC1 || p.size() != planes[0].size())
      detail::fail("Colour planes must be 8-bit and of one size; got a ", p.cols, " x ", p.rows, " plane of type ",
                   p.type(), ".");
  cv::Mat rgb;
  cv::merge(planes.data(), 3, rgb);
  cv::cvtColor(rgb, out, cv::COLOR_RGB2GRAY);
}

}  // namespace histvs::sim
