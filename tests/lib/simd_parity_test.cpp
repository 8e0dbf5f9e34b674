// The library's default (vectorised) path against its scalar reference, at
// the level users see: histograms, dp/dr and the photometric normal
// equations, plain and robust, with one and two threads. tests/kernels holds
// every compiled target to the reference; this holds the wiring.
#include <gtest/gtest.h>

#include <string>

#include "histvs/histogram_grid.hpp"
#include "histvs/photometric.hpp"
#include "histvs/photometric_servo_feature.hpp"
#include "planar_view.hpp"

using namespace histvs;

TEST(SimdParity, HistogramGridMatchesTheScalarReference) {
  const test::View view = test::paperView(test::Texture::klimt);
  const test::Image im = view.image();
  test::DepthImage depth(320, 240);
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) depth.at(v, u) = 0.7f + 0.0005f * u + 0.0003f * v;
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
  const test::Image cur = view.image(poseFromVector(off)), des = view.image();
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

// The robust photometric feature's fused passes (error histogram, Tukey
// scale, weighted normal equations) against docs/derivation.md
// [robust-pixels] as written: L and e materialised in double, median and MAD
// by nth_element (Implementation::scalar). An occluder in the current image
// puts pixels beyond the cut, so the weights decide the result.
TEST(SimdParity, RobustPhotometricFusedPassesMatchTheMaterialisedDefinition) {
  const test::View view = test::paperView(test::Texture::klimt);
  Vector6d off;
  off << 0.004, -0.003, 0.01, 0.01, -0.008, 0.02;
  const test::Image des = view.image();
  test::Image cur = view.image(poseFromVector(off));
  cur.fill(200, 40, 70, 90, 255);
  test::DepthImage depth(320, 240);
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) depth.at(v, u) = 0.7f + 0.0005f * u + 0.0003f * v;
  for (DepthMode mode : {DepthMode::constant, DepthMode::exact})
    for (bool at_desired : {true, false})
      for (int threads : {1, 2}) {
        PhotometricServoOptions o;
        o.robust = true;
        o.depth = mode;
        o.interaction_at_desired = at_desired;
        o.threads = threads;
        o.implementation = Implementation::scalar;
        PhotometricServoFeature materialised(o, view.camera, 320, 240);
        o.implementation = Implementation::simd;
        PhotometricServoFeature fused(o, view.camera, 320, 240);
        materialised.setDesired({greyView(des), depthView(depth), 0.8});
        fused.setDesired({greyView(des), depthView(depth), 0.8});
        const Frame frame{greyView(cur), depthView(depth), 0.8};
        const NormalEquations a = materialised.evaluate(frame), b = fused.evaluate(frame);
        const std::string what = std::string(toString(mode)) + (at_desired ? " at desired" : " at current") +
                                 " threads " + std::to_string(threads);
        EXPECT_LE((a.H - b.H).norm(), 1e-5 * a.H.norm()) << what;
        EXPECT_LE((a.g - b.g).norm(), 1e-5 * a.g.norm()) << what;
        EXPECT_EQ(a.count, b.count) << what;
        EXPECT_NEAR(a.sum_squared_error, b.sum_squared_error, 1e-9 * a.sum_squared_error) << what;
        EXPECT_DOUBLE_EQ(a.feature_error, b.feature_error) << what;
      }
  // The occluder's pixels carry no weight: robust and plain differ.
  PhotometricOptions po;
  Photometric ph(po, view.camera, 320, 240);
  ph.setDesired(greyView(des));
  const NormalEquations plain = ph.normalEquations(greyView(cur), 0.8),
                        robust = ph.robustNormalEquations(greyView(cur), 0.8);
  EXPECT_GT((plain.g - robust.g).norm(), 0.1 * plain.g.norm());
  // The kernels' scalar reference of the fused passes is the definition too.
  po.implementation = Implementation::scalar;
  Photometric ref(po, view.camera, 320, 240);
  ref.setDesired(greyView(des));
  PhotometricServoOptions so;
  so.robust = true;
  so.implementation = Implementation::scalar;
  PhotometricServoFeature materialised(so, view.camera, 320, 240);
  materialised.setDesired({greyView(des), {}, 0.8});
  const NormalEquations a = materialised.evaluate({greyView(cur), {}, 0.8}),
                        c = ref.robustNormalEquations(greyView(cur), 0.8);
  EXPECT_LE((a.H - c.H).norm(), 1e-12 * a.H.norm());
  EXPECT_LE((a.g - c.g).norm(), 1e-12 * a.g.norm());
}

TEST(SimdParity, ThreadCountDoesNotChangeABitOnTheDefaultPath) {
  const test::View view = test::paperView(test::Texture::klimt);
  const test::Image cur = view.image(), des = view.image(poseFromVector(Vector6d::Constant(0.003)));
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
