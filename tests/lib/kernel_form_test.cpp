// The kernel-gradient form (docs/derivation.md [kernel-form]): mass conservation and agreement
// with the spline form where both are exact.
#include <gtest/gtest.h>

#include <cmath>

#include "histvs/histogram_grid.hpp"
#include "planar_view.hpp"

using namespace histvs;

namespace {

// |sum_i dp_k(i)| over sum_i |dp_k(i)|, worst window and axis: 0 when the
// histogram's mass is conserved under motion.
double massLeak(const HistogramGrid& g) {
  double worst = 0;
  for (int k = 0; k < g.windowCount(); ++k) {
    const auto block = g.histogramJacobian().middleRows(static_cast<Eigen::Index>(k) * g.bins(), g.bins());
    for (int j = 0; j < 6; ++j) {
      const double total = block.col(j).cwiseAbs().sum();
      if (total > 0) worst = std::max(worst, std::abs(block.col(j).sum()) / total);
    }
  }
  return worst;
}

// A smooth, low-contrast texture: neighbouring pixels differ by far less
// than a bin, so the spline's linearisation holds over the motion.
test::Image smoothTexture() {
  test::Image t(640, 480);
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u)
      t.at(v, u) = static_cast<std::uint8_t>(
          std::lround(128 + 50 * std::sin(u * 0.013 + 0.4) * std::cos(v * 0.017) + 30 * std::sin((u + 2 * v) * 0.007)));
  return t;
}

}  // namespace

TEST(KernelForm, Cos2WindowsConserveMassHardCellsDoNot) {
  // Each pixel moves its spline weight (1 - f, f) between bins; summed over
  // bins, dp_k = (1/W) sum_x c_k(x), the discrete integral of div(w u),
  // which vanishes when w vanishes on the window's border (cos2), up to the
  // discretisation of the sum. Hard cells have no such border decay and
  // their missing boundary term shows up as a leak of the whole derivative.
  const test::View view = test::paperView(test::Texture::klimt);
  const test::Image im = view.image();
  HistogramGridOptions o;
  o.jacobian = JacobianForm::kernel;
  o.window = WindowShape::cos2;
  HistogramGrid cos2(o, view.camera, 320, 240);
  cos2.compute(greyView(im), 0.8);
  o.window = WindowShape::cell;
  HistogramGrid cell(o, view.camera, 320, 240);
  cell.compute(greyView(im), 0.8);
  const double leak_cos2 = massLeak(cos2), leak_cell = massLeak(cell);
  std::printf("  mass leak |sum dp| / sum |dp|: cos2 %.2e, hard cells %.2f\n", leak_cos2, leak_cell);
  EXPECT_LT(leak_cos2, 0.02);
  EXPECT_GT(leak_cell, 0.3);
}

TEST(KernelForm, AgreesWithTheSplineFormOnASmoothLowContrastTexture) {
  test::View view = test::paperView(test::Texture::procedural);
  view.scene.texture = smoothTexture();
  const test::Image im = view.image(poseFromVector(Vector6d::Constant(0.002)));
  HistogramGridOptions o;
  o.window = WindowShape::cos2;
  o.bins = 16;
  o.jacobian = JacobianForm::spline;
  HistogramGrid spline(o, view.camera, 320, 240);
  o.jacobian = JacobianForm::kernel;
  HistogramGrid kernel(o, view.camera, 320, 240);
  spline.compute(greyView(im), 0.8);
  kernel.compute(greyView(im), 0.8);
  for (int j = 0; j < 6; ++j) {
    const auto a = spline.histogramJacobian().col(j), b = kernel.histogramJacobian().col(j);
    const double cosine = a.dot(b) / (a.norm() * b.norm()), ratio = b.norm() / a.norm();
    std::printf("  axis %d: cos %.4f, kernel / spline norm %.4f\n", j, cosine, ratio);
    EXPECT_GT(cosine, 0.97) << "axis " << j;
    EXPECT_NEAR(ratio, 1.0, 0.05) << "axis " << j;
  }
}
