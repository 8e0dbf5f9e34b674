// Fidelity where the interaction matrix is an approximation: the analytic
// histogram Jacobians against central finite differences of images
// re-rendered at poses r +- h along each axis (sim/scenarios/fidelity.hpp). The
// figures are printed; the bounds are the ones docs/interaction.md derives.
#include <gtest/gtest.h>

#include <cstdio>

#include "fidelity_support.hpp"
#include "histvs_sim/scenarios/fidelity.hpp"

using namespace histvs;

namespace {

sim::FidelityReport measure(test::Texture t, JacobianForm form, WindowShape window, const Pose& at,
                            double prefilter = 0, double step = 4) {
  sim::FidelityCase c = test::fidelityCase(test::simPaperView(t), at, step);
  c.prefilter_sigma = prefilter;
  HistogramGridOptions o;
  o.jacobian = form;
  o.window = window;
  o.bins = 16;
  const sim::FidelityReport r = sim::measureFidelity(c, o);
  char label[64];
  std::snprintf(label, sizeof label, "%-10s %-6s %-8s blur %.1f", test::name(t).c_str(), toString(form).c_str(),
                toString(window).c_str(), prefilter);
  test::printFidelity(label, r);
  return r;
}

Pose offPose() {
  Vector6d r;
  r << 0.003, -0.002, 0.004, 0.3 * M_PI / 180, -0.2 * M_PI / 180, 0.4 * M_PI / 180;
  return poseFromVector(r);
}

}  // namespace

TEST(Fidelity, KernelFormWithCos2WindowsFollowsTheRenderedImages) {
  for (test::Texture t : {test::Texture::klimt, test::Texture::procedural})
    for (const Pose& at : {Pose::Identity(), offPose()}) {
      const auto r = measure(t, JacobianForm::kernel, WindowShape::cos2, at);
      EXPECT_GE(r.overall_bins.cosine, 0.95) << test::name(t);
      EXPECT_GE(r.overall_bins.norm_ratio, 0.9) << test::name(t);
      EXPECT_LE(r.overall_bins.norm_ratio, 1.1) << test::name(t);
      for (const auto& a : r.dp) EXPECT_GE(a.cosine, 0.9) << test::name(t);
    }
}

TEST(Fidelity, SplineFormIsGoodOnlyWhereGradientsAreSmallAgainstABin) {
  // Smooth procedural texture: neighbouring pixels stay well within a bin,
  // the hat spline is linear over the step, the paper's form is accurate.
  for (const Pose& at : {Pose::Identity(), offPose()}) {
    const auto smooth = measure(test::Texture::procedural, JacobianForm::spline, WindowShape::gaussian, at);
    EXPECT_GE(smooth.overall_bins.cosine, 0.95);
    EXPECT_NEAR(smooth.overall_bins.norm_ratio, 1.0, 0.1);
  }
  // The raw Klimt photograph: gradients of tens of grey levels per pixel
  // cross several bins within a pixel of motion, so the linearised spline
  // is far off (measured cos ~0.2, norm ~6x); a 3-pixel pre-filter brings
  // the gradients back under a bin and the form back near the truth.
  const auto raw = measure(test::Texture::klimt, JacobianForm::spline, WindowShape::gaussian, Pose::Identity());
  EXPECT_LT(raw.overall_bins.cosine, 0.5);
  EXPECT_GT(raw.overall_bins.norm_ratio, 2.0);
  const auto blurred = measure(test::Texture::klimt, JacobianForm::spline, WindowShape::gaussian, Pose::Identity(), 3.0);
  EXPECT_GE(blurred.overall_bins.cosine, 0.88);
  EXPECT_NEAR(blurred.overall_bins.norm_ratio, 1.0, 0.15);
  EXPECT_GT(blurred.overall_bins.cosine, raw.overall_bins.cosine + 0.3);
}

TEST(Fidelity, HardCellsWithoutTheBoundaryTermMissTheTranslations) {
  // docs/derivation.md [boundary-term]: the kernel form drops the boundary integral, which is the
  // whole derivative for hard cells (w = 1 inside, dw = 0): tx, ty vanish.
  const auto r = measure(test::Texture::klimt, JacobianForm::kernel, WindowShape::cell, Pose::Identity());
  EXPECT_LT(r.dp[0].norm_ratio, 0.05);
  EXPECT_LT(r.dp[1].norm_ratio, 0.05);
}
