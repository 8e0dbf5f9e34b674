// The library's default (vectorised) path against its scalar reference, at
// the level users see: histograms, dp/dr and the photometric normal
// equations, with one and two threads. tests/kernels holds every compiled
// target to the reference; this holds the wiring.
#include <gtest/gtest.h>

#include "histvs/histogram_grid.hpp"
#include "histvs/photometric.hpp"
#include "test_scenes.hpp"

using namespace histvs;

TEST(SimdParity, HistogramGridMatchesTheScalarReference) {
  const test::View view = test::paperView(test::Texture::klimt);
  const cv::Mat im = view.image();
  cv::Mat depth(240, 320, CV_32FC1);
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) depth.at<float>(v, u) = 0.7f + 0.0005f * u + 0.0003f * v;
  for (JacobianForm form : {JacobianForm::spline, JacobianForm::kernel})
    for (WindowShape window : {WindowShape::gaussian, WindowShape::cos2})
      for (int threads : {1, 2})
        for (bool map : {false, true}) {
          HistogramGridOptions o;
          o.jacobian = form;
          o.window = window;
          o.threads = threads;
          o.bins = 32;
          o.implementation = Implementation::scalar;
          HistogramGrid ref(o, view.camera, 320, 240);
          o.implementation = Implementation::simd;
          HistogramGrid fast(o, view.camera, 320, 240);
          if (map) {
            ref.compute(greyView(im), depthView(depth));
            fast.compute(greyView(im), depthView(depth));
          } else {
            ref.compute(greyView(im), 0.8);
            fast.compute(greyView(im), 0.8);
          }
          EXPECT_LE((ref.histograms() - fast.histograms()).cwiseAbs().maxCoeff(), 1e-6);
          for (int j = 0; j < 6; ++j) {
            const auto a = ref.histogramJacobian().col(j), b = fast.histogramJacobian().col(j);
            EXPECT_LE((a - b).norm(), 1e-5 * a.norm()) << toString(form) << " " << toString(window) << " axis " << j;
          }
        }
}

TEST(SimdParity, PhotometricNormalEquationsMatchTheScalarReference) {
  const test::View view = test::paperView(test::Texture::klimt);
  Vector6d off;
  off << 0.004, -0.003, 0.01, 0.01, -0.008, 0.02;
  const cv::Mat cur = view.image(poseFromVector(off)), des = view.image();
  for (bool at_desired : {true, false})
    for (int threads : {1, 2}) {
      PhotometricOptions o;
      o.interaction_at_desired = at_desired;
      o.threads = threads;
      o.implementation = Implementation::scalar;
      Photometric ref(o, view.camera, 320, 240);
      o.implementation = Implementation::simd;
      Photometric fast(o, view.camera, 320, 240);
      ref.setDesired(greyView(des));
      fast.setDesired(greyView(des));
      const NormalEquations a = ref.normalEquations(greyView(cur), 0.8), b = fast.normalEquations(greyView(cur), 0.8);
      EXPECT_LE((a.H - b.H).norm(), 1e-5 * a.H.norm());
      EXPECT_LE((a.g - b.g).norm(), 1e-5 * a.g.norm());
      EXPECT_EQ(a.count, b.count);
      EXPECT_NEAR(a.sum_squared_error, b.sum_squared_error, 1e-9 * a.sum_squared_error);
    }
}

TEST(SimdParity, ThreadCountDoesNotChangeABitOnTheDefaultPath) {
  const test::View view = test::paperView(test::Texture::klimt);
  const cv::Mat cur = view.image(), des = view.image(poseFromVector(Vector6d::Constant(0.003)));
  PhotometricOptions o;
  Photometric one(o, view.camera, 320, 240);
  o.threads = 2;
  Photometric two(o, view.camera, 320, 240);
  one.setDesired(greyView(des));
  two.setDesired(greyView(des));
  const NormalEquations a = one.normalEquations(greyView(cur), 0.8), b = two.normalEquations(greyView(cur), 0.8);
  EXPECT_TRUE((a.H.array() == b.H.array()).all());
  EXPECT_TRUE((a.g.array() == b.g.array()).all());
}
