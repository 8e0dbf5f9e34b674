// orientationPass (vectorised) against orientationPassScalar, on every
// compiled target the CPU runs. The level is found in float there
// (docs/derivation.md [orientation-level-search]) and from atan2 in double
// here, so a pixel within rounding of the edge between two levels may
// take the neighbouring level, and with it, at a bin's edge, the neighbouring
// base bin. What the library rebuilds from the table is continuous across a
// bin's edge for the histogram, F(j) = A[j] - B[j] + B[j-1], and for the
// spline-value part of its derivative, X[j] - Y[j] + Y[j-1]: both are held
// to 1e-5 of their window's total. The slope part, R, jumps with the base
// bin: its total over the bins is held to 1e-5, each bin to 1e-2 (a few
// pixels' worth).
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <vector>

#include "histvs_kernels/orientation_pass.hpp"
#include "histvs_kernels/simd.hpp"
#include "kernel_test_support.hpp"

namespace histvs::kernels::test {
namespace {

struct Case {
  int width = 160, height = 120, cells = 3;
  GradientFilter gradient = GradientFilter::sobel;
  JacobianForm form = JacobianForm::kernel;
  bool depth_map = false;
  int bins = 12;
  Texture texture = Texture::smooth;
  // Beside the grid, the windows of a 2 x 2 grid, one window over the whole
  // image (more pixels than the level pass adds in float between flushes
  // into double) and a 41 x 41 grid's corner (narrower than a vector):
  // groups of different columns, rows where only some of a group's windows
  // lie, windows alone in their group.
  bool mixed_layout = false;
};

void expectMatchesScalar(const Case& c) {
  std::ostringstream what;
  what << c.width << "x" << c.height << " filter " << static_cast<int>(c.gradient) << " form "
       << static_cast<int>(c.form) << (c.depth_map ? " depth-map" : " constant-Z") << " bins " << c.bins
       << (c.mixed_layout ? " mixed layout" : "");
  SCOPED_TRACE(what.str());
  const TestImage img = makeImage(c.width, c.height, c.texture, 3);
  const TestDepth depth = makeDepth(c.width, c.height, 7);
  const int border = gradientRadius(c.gradient) + 2;
  const WindowGrid grid = makeGrid(c.width, c.height, border, c.cells, WindowKind::cos2);
  const WindowGrid coarse = makeGrid(c.width, c.height, border, 2, WindowKind::cos2);
  const WindowGrid fine = makeGrid(c.width, c.height, border, 41, WindowKind::cos2);
  const WindowGrid whole = makeGrid(c.width, c.height, border, 1, WindowKind::cos2);
  ASSERT_LT(fine.windows.front().u_end - fine.windows.front().u_begin, 8);
  std::vector<Window> windows = grid.windows;
  if (c.mixed_layout) {
    windows.insert(windows.end(), coarse.windows.begin(), coarse.windows.end());
    windows.push_back(whole.windows.front());
    windows.push_back(fine.windows.front());
  }
  OrientationPassInput in;
  in.image = img.view();
  in.depth = c.depth_map ? depth.view() : Depth{nullptr, 0, 0.9};
  in.camera = cameraFor(c.width, c.height);
  in.gradient = c.gradient;
  in.form = c.form;
  in.bins = c.bins;
  in.windows = windows.data();
  in.window_count = static_cast<int>(windows.size());
  std::vector<double> expected(orientationTableSize(in)), actual(expected.size(), -1.0);
  std::vector<float> scratch(orientationScratchFloats(in));
  orientationPassScalar(in, expected.data());
  orientationPass(in, actual.data(), scratch.data());
  const int cols = kOrientationColumns, bins = c.bins;
  for (int k = 0; k < in.window_count; ++k) {
    const double* e = expected.data() + static_cast<std::size_t>(k) * bins * cols;
    const double* a = actual.data() + static_cast<std::size_t>(k) * bins * cols;
    auto histogram = [&](const double* t, int j) { return t[j * cols] - t[j * cols + 1] + t[((j + bins - 1) % bins) * cols + 1]; };
    auto value = [&](const double* t, int j, int c6) {
      return t[j * cols + 2 + c6] - t[j * cols + 8 + c6] + t[((j + bins - 1) % bins) * cols + 8 + c6];
    };
    double mass = 0;
    for (int j = 0; j < bins; ++j) mass += e[j * cols];
    for (int j = 0; j < bins; ++j)
      EXPECT_NEAR(histogram(a, j), histogram(e, j), 1e-5 * mass + 1e-9) << "window " << k << " bin " << j;
    for (int c6 = 0; c6 < 6; ++c6) {
      double vtotal = 0, rtotal_e = 0, rtotal_a = 0, rmag = 0;
      for (int j = 0; j < bins; ++j) {
        vtotal += std::abs(value(e, j, c6));
        rtotal_e += e[j * cols + 14 + c6];
        rtotal_a += a[j * cols + 14 + c6];
        rmag += std::abs(e[j * cols + 14 + c6]);
      }
      for (int j = 0; j < bins; ++j) {
        EXPECT_NEAR(value(a, j, c6), value(e, j, c6), 1e-5 * vtotal + 1e-9)
            << "window " << k << " bin " << j << " column " << c6;
        EXPECT_NEAR(a[j * cols + 14 + c6], e[j * cols + 14 + c6], 1e-2 * rmag + 1e-9)
            << "window " << k << " bin " << j << " slope column " << c6;
      }
      EXPECT_NEAR(rtotal_a, rtotal_e, 1e-5 * rmag + 1e-9) << "window " << k << " slope column " << c6;
    }
  }
}

class OrientationSimd : public PerTarget {};

TEST_P(OrientationSimd, MatchesScalar) {
  int n = 0;
  for (auto [w, h] : {std::pair{160, 120}, std::pair{97, 73}})
    for (GradientFilter f : {GradientFilter::central, GradientFilter::sobel, GradientFilter::visp7})
      for (JacobianForm form : {JacobianForm::kernel, JacobianForm::spline})
        for (bool depth_map : {false, true}) {
          Case c;
          c.width = w;
          c.height = h;
          c.gradient = f;
          c.form = form;
          c.depth_map = depth_map;
          c.bins = n % 3 == 0 ? 8 : n % 3 == 1 ? 12 : 36;
          c.texture = n % 2 == 0 ? Texture::smooth : Texture::random;
          c.mixed_layout = n % 4 < 2;
          ++n;
          expectMatchesScalar(c);
        }
}

TEST_P(OrientationSimd, AFlatImageAddsNothing) {
  TestImage img = makeImage(64, 48, Texture::random, 4);
  for (auto& g : img.pixels) g = 77;
  const WindowGrid grid = makeGrid(64, 48, 4, 2, WindowKind::cos2);
  OrientationPassInput in;
  in.image = img.view();
  in.depth = {nullptr, 0, 1.0};
  in.camera = cameraFor(64, 48);
  in.windows = grid.windows.data();
  in.window_count = static_cast<int>(grid.windows.size());
  std::vector<double> table(orientationTableSize(in), 1.0);
  std::vector<float> scratch(orientationScratchFloats(in));
  orientationPass(in, table.data(), scratch.data());
  for (double t : table) EXPECT_EQ(t, 0.0);
}

// docs/derivation.md [orientation-levels]: level centres at multiples of
// 2 pi / kOrientationLevels, so the axes and diagonals, where 8-bit images
// put many gradients, sit in the middle of a level, never on an edge.
TEST(OrientationLevels, AxesAndDiagonalsAreLevelCentres) {
  constexpr int q = kOrientationLevels / 4;
  EXPECT_EQ(orientationLevel(1, 0), 0);
  EXPECT_EQ(orientationLevel(3, 3), q / 2);
  EXPECT_EQ(orientationLevel(0, 2), q);
  EXPECT_EQ(orientationLevel(-1, 0), 2 * q);
  EXPECT_EQ(orientationLevel(-1, -0.0), 2 * q);
  EXPECT_EQ(orientationLevel(0, -5), 3 * q);
  EXPECT_EQ(orientationLevel(1, -1), 7 * q / 2);
  // Half a level either side of a centre.
  const double half = M_PI / kOrientationLevels;
  EXPECT_EQ(orientationLevel(std::cos(0.99 * half), std::sin(0.99 * half)), 0);
  EXPECT_EQ(orientationLevel(std::cos(1.01 * half), std::sin(1.01 * half)), 1);
  EXPECT_EQ(orientationLevel(std::cos(-0.99 * half), std::sin(-0.99 * half)), 0);
  EXPECT_EQ(orientationLevel(std::cos(-1.01 * half), std::sin(-1.01 * half)), kOrientationLevels - 1);
}

INSTANTIATE_TEST_SUITE_P(Targets, OrientationSimd, ::testing::ValuesIn(compiledTargets()), targetName);

}  // namespace
}  // namespace histvs::kernels::test
