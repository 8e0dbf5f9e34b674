#include "histvs/histogram_grid.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "planar_view.hpp"

using namespace histvs;

namespace {

test::Image randomImage(int w, int h, unsigned seed) {
  test::Image m(w, h);
  std::mt19937 rng(seed);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) m.at(v, u) = static_cast<std::uint8_t>(rng() & 255);
  return m;
}

const CameraParameters kCam{386, 386, 160, 120};

}  // namespace

TEST(HistogramGrid, EveryHistogramSumsToOne) {
  const test::Image images[] = {randomImage(320, 240, 1), test::paperView(test::Texture::klimt).image()};
  test::DepthImage depth(320, 240);
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) depth.at(v, u) = 0.5f + 0.001f * u + 0.002f * v;
  for (const test::Image& im : images)
    for (WindowShape shape : {WindowShape::cell, WindowShape::gaussian, WindowShape::cos2})
      for (JacobianForm form : {JacobianForm::spline, JacobianForm::kernel})
        for (int bins : {2, 3, 16, 32, 256})
          for (auto [gx, gy] : {std::pair{1, 1}, {3, 2}, {5, 5}, {9, 9}})
            for (bool map : {false, true}) {
              HistogramGridOptions o;
              o.window = shape;
              o.jacobian = form;
              o.bins = bins;
              o.grid_x = gx;
              o.grid_y = gy;
              HistogramGrid g(o, kCam, 320, 240);
              if (map)
                g.compute(greyView(im), depthView(depth));
              else
                g.compute(greyView(im), 0.8);
              for (int k = 0; k < g.windowCount(); ++k) {
                ASSERT_NEAR(g.histograms().row(k).sum(), 1.0, 1e-6)
                    << toString(shape) << " " << toString(form) << " bins " << bins << " grid " << gx << "x" << gy;
                ASSERT_GE(g.histograms().row(k).minCoeff(), 0.0);
              }
            }
}

TEST(HistogramGrid, UniformImagesGiveTheSplineWeightsExactly) {
  // A uniform image of level I puts 1 - f in bin floor(Ibar) and f in the
  // next (docs/derivation.md [floor-convention]): the hat spline's two weights, a partition of unity.
  for (int bins : {2, 16, 52, 256})
    for (int level = 0; level < 256; ++level) {
      test::Image im(80, 60, level);
      HistogramGridOptions o;
      o.grid_x = o.grid_y = 2;
      o.bins = bins;
      o.window = WindowShape::cell;
      HistogramGrid g(o, kCam, 80, 60);
      g.compute(greyView(im), 1.0);
      const double ibar = level * (bins - 1) / 255.0;
      const int i0 = std::min(static_cast<int>(std::floor(ibar)), bins - 2);
      const double f = ibar - i0;
      for (int k = 0; k < 4; ++k)
        for (int i = 0; i < bins; ++i) {
          const double expected = i == i0 ? 1 - f : i == i0 + 1 ? f : 0.0;
          ASSERT_NEAR(g.histograms()(k, i), expected, 1e-12) << "bins " << bins << " level " << level << " bin " << i;
        }
    }
}

TEST(HistogramGrid, TwoLevelImageHasExactHistogram) {
  // Left half black, right half white, one hard cell: half the mass in each end bin.
  test::Image im(64, 40, 0);
  im.fill(32, 0, 32, 40, 255);
  HistogramGridOptions o;
  o.grid_x = o.grid_y = 1;
  o.window = WindowShape::cell;
  o.bins = 8;
  o.border = 4;
  HistogramGrid g(o, kCam, 64, 40);
  g.compute(greyView(im), 1.0);
  EXPECT_DOUBLE_EQ(g.histograms()(0, 0), 0.5);
  EXPECT_DOUBLE_EQ(g.histograms()(0, 7), 0.5);
  EXPECT_DOUBLE_EQ(g.histograms().row(0).segment(1, 6).sum(), 0.0);
}

TEST(HistogramGrid, Cos2WindowsTileTheInterior) {
  HistogramGridOptions o;
  o.window = WindowShape::cos2;
  o.grid_x = 5;
  o.grid_y = 4;
  HistogramGrid g(o, kCam, 320, 240);
  const WindowLayout& L = g.layout();
  const int b = o.effectiveBorder();
  const double su = (320.0 - 2 * b) / 6, sv = (240.0 - 2 * b) / 5;
  // Between the first and the last window centre every pixel's weights sum to one.
  for (int v = static_cast<int>(b + sv) + 1; v < 240 - b - sv - 1; v += 3)
    for (int u = static_cast<int>(b + su) + 1; u < 320 - b - su - 1; u += 3) {
      double sum = 0;
      for (int k = 0; k < L.count(); ++k) sum += L.weight(k, u, v);
      ASSERT_NEAR(sum, 1.0, 1e-12) << u << "," << v;
    }
  // And the windows vanish towards the border of the active region.
  for (int k = 0; k < L.count(); ++k) EXPECT_LT(L.weight(k, b, b), 1e-3);
}

TEST(HistogramGrid, SplineFormConservesMassExactly) {
  const test::Image im = test::paperView(test::Texture::klimt).image();
  HistogramGridOptions o;
  o.jacobian = JacobianForm::spline;
  HistogramGrid g(o, kCam, 320, 240);
  g.compute(greyView(im), 0.8);
  for (int k = 0; k < g.windowCount(); ++k) {
    const auto block = g.histogramJacobian().middleRows(static_cast<Eigen::Index>(k) * o.bins, o.bins);
    EXPECT_LT(block.colwise().sum().norm(), 1e-9 * block.norm());
  }
}

// At 640 x 480 the cos2 windows are large enough to be split, and two or
// three threads cut some of them between parts (kernels::histogramPass).
TEST(HistogramGrid, ThreadCountDoesNotChangeABit) {
  for (const int scale : {1, 2}) {
    test::View view = test::paperView(test::Texture::klimt);
    view.width *= scale;
    view.height *= scale;
    view.camera = {386.0 * scale, 386.0 * scale, 160.0 * scale, 120.0 * scale};
    const test::Image im = view.image();
    for (JacobianForm form : {JacobianForm::spline, JacobianForm::kernel}) {
      SCOPED_TRACE(std::to_string(view.width) + (form == JacobianForm::kernel ? " kernel" : " spline"));
      HistogramGridOptions o;
      o.jacobian = form;
      HistogramGrid one(o, view.camera, view.width, view.height);
      one.compute(greyView(im), 0.8);
      for (int threads : {2, 3}) {
        o.threads = threads;
        HistogramGrid many(o, view.camera, view.width, view.height);
        many.compute(greyView(im), 0.8);
        auto expectSame = [&](const char* when) {
          EXPECT_TRUE((one.histograms().array() == many.histograms().array()).all()) << threads << " threads" << when;
          EXPECT_TRUE((one.histogramJacobian().array() == many.histogramJacobian().array()).all())
              << threads << " threads" << when;
          EXPECT_TRUE((one.weightSums().array() == many.weightSums().array()).all()) << threads << " threads" << when;
        };
        expectSame("");
        // A call that no part cuts (the reference's float image) and the
        // same image again: the windows the threads cut are ended again.
        std::vector<double> shifted(static_cast<std::size_t>(view.width) * view.height);
        for (int v = 0; v < view.height; ++v)
          for (int u = 0; u < view.width; ++u)
            shifted[static_cast<std::size_t>(v) * view.width + u] = im.at(v, u) + 0.5;
        many.compute(shifted.data(), view.width, 0.8);
        many.compute(greyView(im), 0.8);
        expectSame(", after a float image");
      }
    }
  }
}
