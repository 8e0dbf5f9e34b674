// jointHistogramPass and jointCurvaturePass (vectorised) against their
// scalar references, on every compiled target the CPU runs.
//
// Criterion: every entry of P, D and S within 1e-9 of the largest magnitude
// of its table block (P, D or S of that window): the vectorised passes
// compute in double, only their order of summation and the per-level spline
// table differ from the references.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "histvs_kernels/joint_histogram.hpp"
#include "histvs_kernels/simd.hpp"
#include "kernel_test_support.hpp"

namespace histvs::kernels::test {
namespace {

constexpr double kTolerance = 1e-9;

void expectClose(const double* a, const double* b, std::size_t n, const char* what, int window) {
  double scale = 0;
  for (std::size_t i = 0; i < n; ++i) scale = std::max(scale, std::abs(b[i]));
  for (std::size_t i = 0; i < n; ++i) ASSERT_NEAR(a[i], b[i], kTolerance * scale + 1e-300) << what << " of window " << window << ", entry " << i;
}

struct Case {
  int width = 120, height = 90;
  Texture texture = Texture::random;
  int cells = 1;
  WindowKind kind = WindowKind::hard;
  int bins = 8, order = 4;
  JacobianForm form = JacobianForm::spline;
  GradientFilter gradient = GradientFilter::central;
  bool depth_map = false;
  bool gradient_from_desired = false;
};

void expectMatchesScalar(const Case& c) {
  std::ostringstream what;
  what << c.width << "x" << c.height << (c.texture == Texture::random ? " random" : " smooth") << " " << c.cells
       << "x" << c.cells << " " << name(c.kind) << " bins=" << c.bins << " order=" << c.order
       << (c.form == JacobianForm::spline ? " spline" : " kernel") << " filter=" << static_cast<int>(c.gradient)
       << (c.depth_map ? " depth-map" : " constant-Z") << (c.gradient_from_desired ? " L from desired" : "");
  SCOPED_TRACE(what.str());
  const TestImage desired = makeImage(c.width, c.height, c.texture, 3);
  const TestImage current = makeImage(c.width, c.height, c.texture, 4);
  const TestDepth depth = makeDepth(c.width, c.height, 11);
  const int border = gradientRadius(c.gradient) + 1;
  const WindowGrid grid = makeGrid(c.width, c.height, border, c.cells, c.kind);

  JointHistogramInput in;
  in.current = current.view();
  in.desired = desired.view();
  if (c.gradient_from_desired) {
    in.gradient_image = desired.pixels.data();
    in.gradient_stride = desired.stride;
  }
  in.depth = c.depth_map ? depth.view() : Depth{nullptr, 0, 0.9};
  in.camera = cameraFor(c.width, c.height);
  in.gradient = c.gradient;
  in.form = c.form;
  in.bins = c.bins;
  in.order = c.order;
  in.windows = grid.windows.data();
  in.window_count = static_cast<int>(grid.windows.size());

  std::vector<double> expected(jointTableSize(in)), actual(jointTableSize(in), -1.0);
  jointHistogramPassScalar(in, expected.data());
  jointHistogramPass(in, actual.data());
  const std::size_t bb = static_cast<std::size_t>(miBinCount(c.bins)) * miBinCount(c.bins);
  for (int k = 0; k < in.window_count; ++k) {
    const std::size_t at = jointTableStride(c.bins) * k;
    expectClose(actual.data() + at, expected.data() + at, bb, "P", k);
    expectClose(actual.data() + at + bb, expected.data() + at + bb, 6 * bb, "D", k);
  }

  // Curvature weights of the shape the library uses: 1 + log(p_ij / p_i).
  std::vector<double> weights(bb * in.window_count);
  for (std::size_t i = 0; i < weights.size(); ++i) weights[i] = 1 + std::log(0.01 + (hash(static_cast<std::uint32_t>(i)) % 97) / 100.0);
  std::vector<double> s_expected(kCurvatureColumns * in.window_count), s_actual(s_expected.size(), -1.0);
  jointCurvaturePassScalar(in, weights.data(), s_expected.data());
  jointCurvaturePass(in, weights.data(), s_actual.data());
  for (int k = 0; k < in.window_count; ++k)
    expectClose(s_actual.data() + kCurvatureColumns * k, s_expected.data() + kCurvatureColumns * k, kCurvatureColumns,
                "S", k);
}

class JointHistogramSimd : public PerTarget {};

TEST_P(JointHistogramSimd, MatchesScalar) {
  int n = 0;
  for (JacobianForm form : {JacobianForm::spline, JacobianForm::kernel})
    for (int order : {3, 4})
      for (GradientFilter f : {GradientFilter::central, GradientFilter::sobel, GradientFilter::visp7}) {
        Case c;
        c.form = form;
        c.order = order;
        c.gradient = f;
        c.texture = n % 2 ? Texture::smooth : Texture::random;
        c.cells = n % 3 == 0 ? 1 : 3;
        c.kind = n % 3 == 0 ? WindowKind::hard : WindowKind::cos2;
        c.bins = n % 4 == 0 ? 8 : n % 4 == 1 ? 2 : n % 4 == 2 ? 16 : 5;
        c.depth_map = n % 5 == 1;
        c.gradient_from_desired = n % 2 == 1;
        c.width = n % 3 == 2 ? 37 : 120;
        c.height = n % 3 == 2 ? 29 : 90;
        ++n;
        expectMatchesScalar(c);
      }
}

INSTANTIATE_TEST_SUITE_P(Targets, JointHistogramSimd, ::testing::ValuesIn(compiledTargets()), targetName);

}  // namespace
}  // namespace histvs::kernels::test
