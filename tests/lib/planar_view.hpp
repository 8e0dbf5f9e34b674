#pragma once
// Test views for the library's suites, which build without the simulator
// (no OpenCV, no Embree): an 8-bit image that owns its pixels, the Klimt
// photograph read from its PGM file (or a procedural texture when it is not
// installed), and a textured plane seen through a pinhole camera, drawn by
// ray-plane intersection and bilinear sampling as the simulator's planar
// renderer draws it.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "histvs/camera.hpp"
#include "histvs/image_view.hpp"
#include "histvs/pose.hpp"

namespace histvs::test {

// An image that owns its pixels, row-major without padding: 8-bit grey
// levels (Image) or depths in metres (DepthImage).
template <class T>
struct Plane {
  int cols = 0, rows = 0;
  std::vector<T> pixels;

  Plane() = default;
  Plane(int w, int h, T fill = T{}) : cols(w), rows(h), pixels(static_cast<std::size_t>(w) * h, fill) {}
  bool empty() const { return pixels.empty(); }
  T& at(int v, int u) { return pixels[static_cast<std::size_t>(v) * cols + u]; }
  T at(int v, int u) const { return pixels[static_cast<std::size_t>(v) * cols + u]; }
  T* row(int v) { return pixels.data() + static_cast<std::size_t>(v) * cols; }
  const T* row(int v) const { return pixels.data() + static_cast<std::size_t>(v) * cols; }
  ImageView<T> view() const { return ImageView<T>(pixels.data(), cols, rows, cols); }
  // Sets the pixels of the rectangle [u0, u0 + w) x [v0, v0 + h) to `value`.
  void fill(int u0, int v0, int w, int h, T value) {
    for (int v = v0; v < v0 + h; ++v) std::fill(row(v) + u0, row(v) + u0 + w, value);
  }
};
using Image = Plane<std::uint8_t>;
using DepthImage = Plane<float>;

inline GreyView greyView(const Image& image) { return image.view(); }
inline DepthView depthView(const DepthImage& depth) { return depth.view(); }

// Every grey level clamped to [lo, hi].
inline Image clamped(Image image, std::uint8_t lo, std::uint8_t hi) {
  for (std::uint8_t& p : image.pixels) p = std::clamp(p, lo, hi);
  return image;
}

// A binary PGM (P5, maxval 255) file; throws std::runtime_error on any other.
inline Image readPgm(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string magic;
  int w = 0, h = 0, maxval = 0;
  auto number = [&](int& x) {
    in >> std::ws;
    while (in.peek() == '#') {
      std::string comment;
      std::getline(in, comment);
      in >> std::ws;
    }
    in >> x;
  };
  in >> magic;
  number(w);
  number(h);
  number(maxval);
  if (!in || magic != "P5" || w < 1 || h < 1 || maxval != 255)
    throw std::runtime_error("'" + path + "' is not an 8-bit binary PGM file");
  in.get();
  Image out(w, h);
  in.read(reinterpret_cast<char*>(out.pixels.data()), static_cast<std::streamsize>(out.pixels.size()));
  if (!in) throw std::runtime_error("'" + path + "' ends before its pixels do");
  return out;
}

// Where Debian's visp-images-data puts the Klimt photograph, or "".
inline std::string klimtPath() {
  std::vector<std::string> candidates;
  if (const char* env = std::getenv("VISP_INPUT_IMAGE_PATH")) candidates.push_back(std::string(env) + "/Klimt/Klimt.pgm");
  candidates.insert(candidates.end(), {"/usr/share/visp-images-data/ViSP-images/Klimt/Klimt.pgm",
                                       "/usr/share/visp-images-data/Klimt/Klimt.pgm"});
  for (const std::string& c : candidates)
    if (std::filesystem::exists(c)) return c;
  return {};
}

// Sinusoids from coarse to fine with 1/f amplitudes, stretched to [8, 247]:
// texture at every scale the histograms and gradients see.
inline Image proceduralTexture(int width, int height, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  constexpr int kSinusoids = 48;
  std::vector<double> f(static_cast<std::size_t>(width) * height, 0.0);
  for (int n = 0; n < kSinusoids; ++n) {
    const double freq = 2.0 * std::pow(2.0, 5.0 * U(rng));  // cycles per image width
    const double ang = 2 * M_PI * U(rng), phase = 2 * M_PI * U(rng);
    const double kx = 2 * M_PI * freq * std::cos(ang) / width, ky = 2 * M_PI * freq * std::sin(ang) / width;
    const double amp = 1.0 / std::sqrt(freq);
    for (int v = 0; v < height; ++v)
      for (int u = 0; u < width; ++u) f[static_cast<std::size_t>(v) * width + u] += amp * std::sin(kx * u + ky * v + phase);
  }
  const auto [lo, hi] = std::minmax_element(f.begin(), f.end());
  const double a = *lo, scale = 239.0 / (*hi - *lo);
  Image out(width, height);
  for (std::size_t i = 0; i < f.size(); ++i) out.pixels[i] = static_cast<std::uint8_t>(std::lround(8.0 + (f[i] - a) * scale));
  return out;
}

enum class Texture { klimt, procedural };

inline std::string name(Texture t) { return t == Texture::klimt ? "klimt" : "procedural"; }

inline Image texture(Texture t) {
  if (t == Texture::klimt && !klimtPath().empty()) return readPgm(klimtPath());
  return proceduralTexture(640, 480, 7);
}

// Bilinear sampling with texel centres at integer coordinates, clamped at the edges.
inline double sample(const Image& t, double tu, double tv) {
  tu = std::clamp(tu, 0.0, t.cols - 1.0);
  tv = std::clamp(tv, 0.0, t.rows - 1.0);
  const int u0 = std::min(static_cast<int>(tu), t.cols - 2), v0 = std::min(static_cast<int>(tv), t.rows - 2);
  const double a = tu - u0, b = tv - v0;
  const double top = t.at(v0, u0) + a * (t.at(v0, u0 + 1) - t.at(v0, u0));
  const double bottom = t.at(v0 + 1, u0) + a * (t.at(v0 + 1, u0 + 1) - t.at(v0 + 1, u0));
  return top + b * (bottom - top);
}

// A textured rectangle in the plane z = 0 of its frame, centred on its origin.
struct PlanarScene {
  Image texture;
  double width_m = 1.44, height_m = 1.032;
};

// A planar scene and a camera in front of it.
struct View {
  PlanarScene scene;
  CameraParameters camera;
  int width = 320, height = 240;
  double distance = 0.8;
  int background = 0;  // the grey level of pixels that see no texture

  // Pose of the object for a camera displaced by cdMc from the desired one.
  Pose cMo(const Pose& cdMc = Pose::Identity()) const {
    Vector6d d;
    d << 0, 0, distance, 0, 0, 0;
    return cdMc.inverse() * poseFromVector(d);
  }
  // The view, and when `depth` is given the depth Z of every pixel (0 where
  // the ray misses the rectangle).
  Image image(const Pose& cdMc = Pose::Identity(), DepthImage* depth = nullptr) const {
    const Pose pose = cMo(cdMc);
    const Eigen::Matrix3d R = pose.linear();
    const Eigen::Vector3d o = pose.translation(), n = R.col(2);
    const Image& t = scene.texture;
    const double sx = t.cols / scene.width_m, sy = t.rows / scene.height_m, no = n.dot(o);
    Image out(width, height, static_cast<std::uint8_t>(background));
    if (depth) *depth = DepthImage(width, height, 0.0f);
    for (int v = 0; v < height; ++v)
      for (int u = 0; u < width; ++u) {
        // The ray d = (x, y, 1) meets the plane n.(X - o) = 0 at Z = n.o / n.d.
        const Eigen::Vector3d d((u - camera.u0) / camera.px, (v - camera.v0) / camera.py, 1.0);
        const double z = no / n.dot(d);
        if (!(std::isfinite(z) && z > 0)) continue;
        const Eigen::Vector3d X = R.transpose() * (z * d - o);
        const double tu = (X.x() + 0.5 * scene.width_m) * sx - 0.5, tv = (X.y() + 0.5 * scene.height_m) * sy - 0.5;
        if (!(tu >= -0.5 && tu <= t.cols - 0.5 && tv >= -0.5 && tv <= t.rows - 0.5)) continue;
        out.at(v, u) = static_cast<std::uint8_t>(sample(t, tu, tv) + 0.5);
        if (depth) depth->at(v, u) = static_cast<float>(z);
      }
    return out;
  }
};

// The paper-6dof scene (plane 1.44 x 1.032 m at 0.8 m, 45 deg field of view).
inline View paperView(Texture t) {
  View v;
  v.scene.texture = texture(t);
  v.camera = {386, 386, 160, 120};
  return v;
}

}  // namespace histvs::test
