// The zero-mean normalised photometric feature (docs/derivation.md
// [zncc-error], [zncc-plane], [zncc-normal-equations]): its one-pass normal
// equations equal the ones formed from its residuals and Jacobian pixel by
// pixel; its gradient follows the re-rendered images; it does not see a
// change of gain and offset, nor a plane with the plane option; bad input
// gets a sentence.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "histvs/error.hpp"
#include "histvs/photometric.hpp"
#include "histvs/window_layout.hpp"
#include "histvs/zncc_servo_feature.hpp"
#include "planar_view.hpp"

using namespace histvs;

namespace {

// H = sum J^T J and g = sum J^T r from the residuals r = n - n* and their
// Jacobian J = (Q L - n c) / sigma, tile by tile, pixel by pixel.
// A valid pixel's residual n - n*, in the desired image's grey levels.
struct PixelResidual {
  int u, v;
  double r;
};

// `tiles`, when given, receives each active tile's own equations (count: its
// N), `residuals` each valid pixel's residual of an active tile; `levels`,
// when given, holds the current grey levels in place of cur's (whose
// gradients L still uses).
NormalEquations materialised(const ZnccServoOptions& o, const test::View& view, const test::Image& des,
                             const test::Image& cur, std::vector<NormalEquations>* tiles = nullptr,
                             std::vector<PixelResidual>* residuals = nullptr, const test::Image* levels = nullptr) {
  PhotometricOptions po;
  po.gradient = o.gradient;
  po.border = o.border;
  po.interaction_at_desired = o.interaction_at_desired;
  po.implementation = Implementation::scalar;
  Photometric photometric(po, view.camera, 320, 240);
  photometric.setDesired(greyView(des));
  Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> L;
  Eigen::VectorXd e;
  photometric.interaction(greyView(cur), 0.8, L, e);
  const int inner_w = 320 - 2 * o.border;
  const WindowLayout layout(320, 240, o.border, o.tiles_x, o.tiles_y, WindowShape::cell, 0.5);
  NormalEquations ne;
  for (const kernels::Window& w : layout.windows()) {
    std::vector<int> rows, us, vs;
    std::vector<double> I, D, pu, pv;
    for (int v = w.v_begin; v < w.v_end; ++v)
      for (int u = w.u_begin; u < w.u_end; ++u) {
        const int i = (levels ? *levels : cur).at(v, u), d = des.at(v, u);
        if (i < o.valid_low || i > o.valid_high || d < o.valid_low || d > o.valid_high) continue;
        rows.push_back((v - o.border) * inner_w + (u - o.border));
        us.push_back(u);
        vs.push_back(v);
        I.push_back(i);
        D.push_back(d);
        pu.push_back((u - 0.5 * (w.u_begin + w.u_end - 1)) / (w.u_end - w.u_begin));
        pv.push_back((v - 0.5 * (w.v_begin + w.v_end - 1)) / (w.v_end - w.v_begin));
      }
    const int N = static_cast<int>(rows.size());
    Eigen::MatrixXd B(N, o.plane ? 3 : 1), Lt(N, 6);
    Eigen::VectorXd vi(N), vd(N);
    for (int k = 0; k < N; ++k) {
      B(k, 0) = 1;
      if (o.plane) B(k, 1) = pu[k], B(k, 2) = pv[k];
      vi(k) = I[k];
      vd(k) = D[k];
      Lt.row(k) = L.row(rows[k]);
    }
    const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(N, N) - B * (B.transpose() * B).ldlt().solve(B.transpose());
    const Eigen::VectorXd qi = Q * vi, qd = Q * vd;
    const double sigma = std::sqrt(qi.squaredNorm() / N), sigma_d = std::sqrt(qd.squaredNorm() / N);
    if (sigma < o.min_sigma || sigma_d < o.min_sigma) continue;
    const Eigen::VectorXd n = qi / sigma, nd = qd / sigma_d, r = n - nd;
    const Eigen::VectorXd& nj = o.interaction_at_desired ? nd : n;
    const double sj = o.interaction_at_desired ? sigma_d : sigma;
    const Eigen::RowVectorXd c = nj.transpose() * Lt / N;
    const Eigen::MatrixXd J = (Q * Lt - nj * c) / sj;
    ne.H += J.transpose() * J;
    ne.g += J.transpose() * r;
    ne.sum_squared_error += r.squaredNorm();
    if (tiles) {
      NormalEquations t;
      t.H = J.transpose() * J;
      t.g = J.transpose() * r;
      t.sum_squared_error = r.squaredNorm();
      t.count = N;
      tiles->push_back(t);
    }
    if (residuals)
      for (int k = 0; k < N; ++k) residuals->push_back({us[k], vs[k], r(k) * sigma_d});
  }
  return ne;
}

void expectClose(const NormalEquations& a, const NormalEquations& b, double tol, const char* what) {
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j)
      EXPECT_NEAR(a.H(i, j), b.H(i, j), tol * std::sqrt(b.H(i, i) * b.H(j, j))) << what << " H " << i << j;
    EXPECT_NEAR(a.g(i), b.g(i), tol * std::sqrt(b.H(i, i) * b.sum_squared_error)) << what << " g " << i;
  }
  EXPECT_NEAR(a.sum_squared_error, b.sum_squared_error, tol * b.sum_squared_error) << what;
}

test::Image relit(const test::Image& m, double gain, double offset, double ramp_per_px) {
  test::Image out(m.cols, m.rows);
  for (int v = 0; v < m.rows; ++v)
    for (int u = 0; u < m.cols; ++u)
      out.at(v, u) = static_cast<std::uint8_t>(std::clamp(std::lrint(gain * m.at(v, u) + offset + ramp_per_px * u), 0L, 255L));
  return out;
}

}  // namespace

TEST(Zncc, OnePassNormalEquationsEqualThePixelByPixelOnes) {
  const test::View view = test::paperView(test::Texture::klimt);
  const test::Image des = view.image();
  Vector6d r;
  r << 0.004, -0.003, 0.006, 0.004, 0.003, -0.005;
  const test::Image cur = relit(view.image(poseFromVector(r)), 1.2, -10, 0.1);  // some pixels saturate
  for (bool plane : {false, true})
    for (bool at_desired : {false, true}) {
      ZnccServoOptions o;
      o.plane = plane;
      o.interaction_at_desired = at_desired;
      const NormalEquations ref = materialised(o, view, des, cur);
      for (Implementation impl : {Implementation::scalar, Implementation::simd}) {
        o.implementation = impl;
        ZnccServoFeature f(o, view.camera, 320, 240);
        f.setDesired({greyView(des), {}, 0.8});
        const NormalEquations ne = f.evaluate({greyView(cur), {}, 0.8});
        EXPECT_EQ(f.activeTiles(), 48);
        expectClose(ne, ref, impl == Implementation::scalar ? 1e-9 : 1e-5,
                    (std::string(plane ? "plane " : "mean ") + (at_desired ? "desired " : "current ") + toString(impl))
                        .c_str());
      }
    }
}

TEST(Zncc, ItsGradientFollowsTheReRenderedImages) {
  // d|r|^2/dv = 2 J^T r = 2 g: against central differences of the error of
  // re-rendered images, axis by axis, at a pose a little off the goal.
  const test::View view = test::paperView(test::Texture::klimt);
  const test::Image des = view.image();
  Vector6d off;
  off << 0.01, -0.008, 0.012, 0.6 * M_PI / 180, -0.5 * M_PI / 180, 0.8 * M_PI / 180;
  const Pose cdMc = poseFromVector(off);
  ZnccServoOptions o;
  ZnccServoFeature f(o, view.camera, 320, 240);
  f.setDesired({greyView(des), {}, 0.8});
  const test::Image cur = view.image(cdMc);
  const NormalEquations ne = f.evaluate({greyView(cur), {}, 0.8});
  Vector6d numeric;
  for (int j = 0; j < 6; ++j) {
    const double h = 1e-3;  // 1 mm or 1 mrad: about a pixel of image motion
    Vector6d step = Vector6d::Zero();
    step(j) = h;
    const test::Image plus = view.image(cdMc * expSE3(step)), minus = view.image(cdMc * expSE3(-step));
    numeric(j) = (f.evaluate({greyView(plus), {}, 0.8}).sum_squared_error -
                  f.evaluate({greyView(minus), {}, 0.8}).sum_squared_error) /
                 (2 * h);
  }
  const Vector6d analytic = 2 * ne.g;
  const double cosine = analytic.dot(numeric) / (analytic.norm() * numeric.norm());
  std::printf("  zncc gradient: cosine %.4f, norm ratio %.3f\n", cosine, analytic.norm() / numeric.norm());
  EXPECT_GT(cosine, 0.95);
  EXPECT_NEAR(analytic.norm() / numeric.norm(), 1.0, 0.2);
}

TEST(Zncc, AGainAnOffsetAndWithThePlaneALightingGradientLeaveItUnchanged) {
  const test::View view = test::paperView(test::Texture::klimt);
  const test::Image des = view.image();
  Vector6d r;
  r << 0.003, 0.002, -0.004, 0.002, -0.003, 0.004;
  // Grey levels in 40..142, so that 2 I - 30 stays an exact integer inside 1..254.
  const test::Image base = relit(view.image(poseFromVector(r)), 0.4, 40, 0);
  const test::Image desired = relit(des, 0.4, 40, 0);
  auto evaluate = [&](const ZnccServoOptions& o, const test::Image& cur) {
    ZnccServoFeature f(o, view.camera, 320, 240);
    f.setDesired({greyView(desired), {}, 0.8});
    return f.evaluate({greyView(cur), {}, 0.8});
  };
  ZnccServoOptions mean;
  mean.plane = false;
  ZnccServoOptions plane;
  for (const ZnccServoOptions& o : {mean, plane}) {
    const NormalEquations a = evaluate(o, base), b = evaluate(o, relit(base, 2, -30, 0));
    EXPECT_NEAR(a.feature_error, b.feature_error, 1e-6 * a.feature_error);  // float sums
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(a.g(i), b.g(i), 1e-6 * a.g.norm());
  }
  // A lighting gradient of 0.25 grey levels per pixel (80 across the image):
  // the plane takes it out, up to the rounding to 8 bits; the mean alone
  // does not.
  const test::Image ramp = relit(base, 1, 0, 0.25);
  const double plane_change = std::abs(evaluate(plane, ramp).feature_error - evaluate(plane, base).feature_error);
  const double mean_change = std::abs(evaluate(mean, ramp).feature_error - evaluate(mean, base).feature_error);
  std::printf("  ramp: error change %.3g with the plane, %.3g with the mean\n", plane_change, mean_change);
  EXPECT_LT(plane_change, 0.1 * mean_change);
}

// A textured patch over the right part of the image, as an occluder that
// entered the view.
test::Image occluded(const test::Image& m) {
  test::Image out = m;
  for (int v = 60; v < 160; ++v)
    for (int u = 200; u < 300; ++u) out.at(v, u) = static_cast<std::uint8_t>(40 + (u * 7 + v * 13) % 170);
  return out;
}

// Tukey's weight of [robust-windows] for each value, from their median and MAD.
std::vector<double> tukey(const std::vector<double>& d) {
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  const double med = median(d);
  std::vector<double> dev;
  for (double x : d) dev.push_back(std::abs(x - med));
  const double spread = std::max(1.4826 * median(dev), 0.1 * med + 1e-9);
  std::vector<double> w;
  for (double x : d) {
    const double r = std::max(0.0, x - med) / (4.685 * spread);
    w.push_back(r < 1 ? (1 - r * r) * (1 - r * r) : 0.0);
  }
  return w;
}

TEST(Zncc, RobustWeightsLeaveOutOutlyingPixelsThenWeighTheTiles) {
  // [robust-tile-pixels] then [robust-tiles], computed here from the
  // pixel-by-pixel tiles with sorting for the medians, against the feature.
  const test::View view = test::paperView(test::Texture::klimt);
  const test::Image des = view.image();
  Vector6d r;
  r << 0.004, -0.003, 0.006, 0.004, 0.003, -0.005;
  const test::Image cur = occluded(relit(view.image(poseFromVector(r)), 1.1, -5, 0.05));
  ZnccServoOptions o;
  o.robust = true;
  std::vector<PixelResidual> residuals;
  materialised(o, view, des, cur, nullptr, &residuals);
  std::vector<double> values;
  for (const PixelResidual& p : residuals) values.push_back(p.r);
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  const double med = sorted[sorted.size() / 2];
  std::vector<double> dev;
  for (double x : values) dev.push_back(std::abs(x - med));
  std::sort(dev.begin(), dev.end());
  const double cut = 4.685 * std::max(1.4826 * dev[dev.size() / 2], 1.0);
  test::Image masked = cur;
  int left_out = 0;
  for (const PixelResidual& p : residuals)
    if (std::abs(p.r - med) > cut) {
      masked.at(p.v, p.u) = 0;
      ++left_out;
    }
  // Off the goal the whole view is misaligned and its spread is wide: some
  // pixels go, not all of the patch's.
  EXPECT_GT(left_out, 500);
  EXPECT_LT(left_out, 0.2 * static_cast<double>(residuals.size()));

  std::vector<NormalEquations> tiles;
  materialised(o, view, des, cur, &tiles, nullptr, &masked);  // the gradients stay cur's
  ASSERT_GE(tiles.size(), 44u);
  std::vector<double> d;
  for (const NormalEquations& t : tiles) d.push_back(std::sqrt(t.sum_squared_error / t.count));
  const std::vector<double> w = tukey(d);
  NormalEquations ref;
  for (std::size_t t = 0; t < tiles.size(); ++t) {
    ref.H += w[t] * tiles[t].H;
    ref.g += w[t] * tiles[t].g;
    ref.sum_squared_error += w[t] * tiles[t].sum_squared_error;
  }
  for (Implementation impl : {Implementation::scalar, Implementation::simd}) {
    o.implementation = impl;
    ZnccServoFeature f(o, view.camera, 320, 240);
    f.setDesired({greyView(des), {}, 0.8});
    expectClose(f.evaluate({greyView(cur), {}, 0.8}), ref, impl == Implementation::scalar ? 1e-9 : 1e-5,
                toString(impl).c_str());
  }
}

TEST(Zncc, RobustTilesKeepTheGoalWhereTheOccluderWouldMoveIt) {
  // At the desired pose, with the light changed and the patch over a part
  // of the view: the plain feature's gradient pulls away from the goal, the
  // robust one's is nearly nothing.
  const test::View view = test::paperView(test::Texture::klimt);
  const test::Image des = view.image();
  const test::Image cur = occluded(relit(des, 1.2, -10, 0.1));
  auto gradient = [&](bool robust) {
    ZnccServoOptions o;
    o.robust = robust;
    ZnccServoFeature f(o, view.camera, 320, 240);
    f.setDesired({greyView(des), {}, 0.8});
    const NormalEquations ne = f.evaluate({greyView(cur), {}, 0.8});
    return Vector6d(ne.H.ldlt().solve(ne.g));  // the Gauss-Newton step it would take
  };
  const Vector6d plain = gradient(false), robust = gradient(true);
  // [robust-tile-pixels] at the goal: the patch's pixels, and others only in
  // the tiles it touches, whose fit it spoils (a tile is 38 x 37 pixels).
  ZnccServoOptions o;
  o.robust = true;
  std::vector<PixelResidual> residuals;
  materialised(o, view, des, cur, nullptr, &residuals);
  std::vector<double> dev;
  for (const PixelResidual& p : residuals) dev.push_back(std::abs(p.r));
  std::sort(dev.begin(), dev.end());
  const double cut = 4.685 * std::max(1.4826 * dev[dev.size() / 2], 1.0);
  int in_patch = 0, beside = 0, elsewhere = 0;
  for (const PixelResidual& p : residuals)
    if (std::abs(p.r) > cut) {
      if (p.u >= 200 && p.u < 300 && p.v >= 60 && p.v < 160)
        ++in_patch;
      else if (p.u >= 200 - 38 && p.u < 300 + 38 && p.v >= 60 - 37 && p.v < 160 + 37)
        ++beside;
      else
        ++elsewhere;
    }
  std::printf("  left out at the goal: %d pixels of the patch, %d beside it, %d elsewhere\n", in_patch, beside,
              elsewhere);
  EXPECT_GT(in_patch, 0.6 * 100 * 100);
  EXPECT_EQ(elsewhere, 0);
  std::printf("  step at the goal: %.3g plain, %.3g robust\n", plain.norm(), robust.norm());
  EXPECT_GT(plain.norm(), 1e-3);
  EXPECT_LT(robust.norm(), 0.02 * plain.norm());
}

TEST(Zncc, BadInputGetsASentence) {
  const CameraParameters camera{386, 386, 160, 120};
  ZnccServoOptions o;
  o.tiles_x = 40;
  EXPECT_THROW(ZnccServoFeature(o, camera, 320, 240), InvalidArgument);
  o = {};
  o.border = 1;  // under the 7-tap filter's reach
  EXPECT_THROW(ZnccServoFeature(o, camera, 320, 240), InvalidArgument);
  o = {};
  o.valid_low = 200;
  o.valid_high = 100;
  EXPECT_THROW(o.validate(), InvalidArgument);
  o = {};
  o.robust = true;
  o.valid_low = 0;  // a pixel set to 0 would stay in the sums
  try {
    o.validate();
    ADD_FAILURE() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("needs valid_low >= 1; got 0"), std::string::npos) << e.what();
  }
  ZnccServoFeature f({}, camera, 320, 240);
  test::Image small(100, 100, 0);
  try {
    f.setDesired({greyView(small), {}, 1});
    ADD_FAILURE() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("100 x 100"), std::string::npos) << e.what();
  }
}
