#pragma once
// Shared fixtures of the kernel tests: deterministic textures and depth maps,
// the three window families (hard cells, Gaussian-weighted cells, the
// half-overlapping cos^2 windows of docs/derivation.md [cos2-window]), and a
// test base that runs each test once per compiled SIMD target.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <ostream>
#include <string>
#include <vector>

#include "histvs_kernels/simd.hpp"

namespace histvs::kernels {

// Names test instances' targets in gtest's messages.
inline void PrintTo(const SimdTarget& t, std::ostream* os) { *os << t.name; }

}  // namespace histvs::kernels

namespace histvs::kernels::test {

inline std::uint32_t hash(std::uint32_t a) {
  a ^= a >> 16;
  a *= 0x7feb352dU;
  a ^= a >> 15;
  a *= 0x846ca68bU;
  a ^= a >> 16;
  return a;
}

enum class Texture { random, smooth, flat };

// An 8-bit image with a stride wider than its width, so that stride and
// width are never confused.
struct TestImage {
  int width = 0, height = 0;
  std::ptrdiff_t stride = 0;
  std::vector<std::uint8_t> pixels;

  GreyImage view() const { return {pixels.data(), width, height, stride}; }
};

inline TestImage makeImage(int width, int height, Texture texture, std::uint32_t seed) {
  TestImage img{width, height, width + 5, {}};
  img.pixels.assign(static_cast<std::size_t>(img.stride) * height, 0);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      double value;
      if (texture == Texture::random) {
        value = hash(seed * 2654435761U + static_cast<std::uint32_t>(v * 4099 + u)) & 0xff;
      } else if (texture == Texture::flat) {
        value = 77 + seed % 100;  // one level
      } else {
        // Slow sinusoids: long runs of equal levels, all 256 levels reached.
        value = 127.5 + 90 * std::sin(u / 7.3 + seed) * std::cos(v / 11.1) + 37 * std::sin((u + 2 * v) / 23.0);
      }
      img.pixels[static_cast<std::size_t>(v) * img.stride + u] =
          static_cast<std::uint8_t>(std::lround(std::fmin(255.0, std::fmax(0.0, value))));
    }
  return img;
}

// A smooth positive depth field with a little noise, in metres.
struct TestDepth {
  std::ptrdiff_t stride = 0;
  std::vector<float> z;

  Depth view() const { return {z.data(), stride, 1.0}; }
};

inline TestDepth makeDepth(int width, int height, std::uint32_t seed) {
  TestDepth d{width + 3, {}};
  d.z.assign(static_cast<std::size_t>(d.stride) * height, 1.0f);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const double noise = (hash(seed + static_cast<std::uint32_t>(v * 7919 + u)) & 0xffff) / 65535.0 - 0.5;
      d.z[static_cast<std::size_t>(v) * d.stride + u] =
          static_cast<float>(0.8 + 0.3 * std::sin(u / 17.0) * std::cos(v / 13.0) + 0.002 * noise);
    }
  return d;
}

inline Intrinsics cameraFor(int width, int height) {
  return {1.1 * width, 1.1 * width, (width - 1) / 2.0 + 0.3, (height - 1) / 2.0 - 0.2};
}

enum class WindowKind { hard, gaussian, cos2 };

inline const char* name(WindowKind k) {
  return k == WindowKind::hard ? "hard" : k == WindowKind::gaussian ? "gaussian" : "cos2";
}

// One axis of a separable window: pixel range and weight tables.
struct Axis {
  int begin = 0, end = 0;
  int split = 0;  // Window::v_split of the windows on this axis
  std::vector<double> w, dw;
};

// The `cells` axes covering [border, size - border).
inline std::vector<Axis> makeAxes(int size, int border, int cells, WindowKind kind) {
  const int lo = border, n = size - 2 * border;
  std::vector<Axis> axes;
  for (int k = 0; k < cells; ++k) {
    Axis a;
    double centre = 0, reach = 0;
    if (kind == WindowKind::cos2) {
      // docs/derivation.md [cos2-window]: centres lo - 1/2 + (k + 1) s, half-width s = n / (G + 1).
      reach = static_cast<double>(n) / (cells + 1);
      centre = lo - 0.5 + (k + 1) * reach;
      a.begin = std::max(lo, static_cast<int>(std::floor(centre - reach)) + 1);
      a.end = std::min(lo + n, static_cast<int>(std::ceil(centre + reach)));
    } else {
      // Equal cells, the remainder spread evenly (docs/derivation.md section 3, `cell` windows).
      a.begin = lo + k * n / cells;
      a.end = lo + (k + 1) * n / cells;
      centre = (a.begin + a.end - 1) / 2.0;
      reach = (a.end - a.begin) / 2.0;
    }
    for (int u = a.begin; u < a.end; ++u) {
      const double du = u - centre;
      double w = 1, dw = 0;
      if (kind == WindowKind::gaussian) {
        const double h = reach * reach;
        w = std::exp(-du * du / h);
        dw = -2 * du / h * w;
      } else if (kind == WindowKind::cos2) {
        const double s = std::numbers::pi / (2 * reach);
        w = std::cos(s * du) * std::cos(s * du);
        dw = -s * std::sin(2 * s * du);
      }
      a.w.push_back(w);
      a.dw.push_back(dw);
    }
    axes.push_back(std::move(a));
  }
  // As the library's cos2 layout: split where the next window starts.
  if (kind == WindowKind::cos2 && cells > 1)
    for (int k = 0; k < cells; ++k) axes[k].split = k + 1 < cells ? axes[k + 1].begin : axes[k - 1].end;
  return axes;
}

// A cells x cells grid of separable windows inside the border; the axes own
// the weight tables the windows point into.
struct WindowGrid {
  std::vector<Axis> u_axes, v_axes;
  std::vector<Window> windows;
};

inline WindowGrid makeGrid(int width, int height, int border, int cells, WindowKind kind) {
  WindowGrid g{makeAxes(width, border, cells, kind), makeAxes(height, border, cells, kind), {}};
  for (const Axis& av : g.v_axes)
    for (const Axis& au : g.u_axes)
      g.windows.push_back(
          {au.begin, au.end, av.begin, av.end, au.w.data(), av.w.data(), au.dw.data(), av.dw.data(), av.split});
  return g;
}

// Runs each test once per compiled target; targets the CPU cannot run are
// skipped, and the skip message names them.
class PerTarget : public ::testing::TestWithParam<SimdTarget> {
 protected:
  void SetUp() override {
    const SimdTarget& t = GetParam();
    if (!t.cpu_supported) GTEST_SKIP() << "target " << t.name << " is compiled but this CPU cannot run it";
    ASSERT_TRUE(forceTarget(t.id)) << t.name;
    ASSERT_EQ(activeTarget(), t.name);
  }
  void TearDown() override { resetTarget(); }
};

inline std::string targetName(const ::testing::TestParamInfo<SimdTarget>& info) { return info.param.name; }

}  // namespace histvs::kernels::test
