// Exactness where the math is exact (docs/derivation.md [histogram] to [l-rho]): perturbing the image
// intensities along a column of the luminance interaction, I + eps L_I[:, j],
// is what the spline form differentiates, so its dp/dr, L_rho and
// bin-residual Jacobian must match central finite differences to rounding.
#include <gtest/gtest.h>

#include <vector>

#include "histvs/histogram_grid.hpp"
#include "histvs/matusita.hpp"
#include "histvs/photometric.hpp"
#include "planar_view.hpp"

using namespace histvs;

namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;

struct Case {
  test::Image image, desired_image;
  CameraParameters cam{386, 386, 160, 120};
  double z = 0.8;
  HistogramGridOptions options;
  RowMatrix L_I;  // per pixel inside the border, raster order
  int border = 0;
};

Case makeCase(test::Texture t, WindowShape window, GradientFilter gradient) {
  Case s;
  const test::View view = test::paperView(t);
  Vector6d off;
  off << 0.004, -0.003, 0.01, 0.01, -0.008, 0.02;
  s.image = view.image(poseFromVector(off));
  s.desired_image = view.image();
  // 31 = Nc - 1 is prime to 255, so no 8-bit level in 1..254 sits on a knot
  // of the hat spline, where the derivative jumps.
  s.image = test::clamped(s.image, 1, 254);
  s.options.bins = 32;
  s.options.window = window;
  s.options.jacobian = JacobianForm::spline;
  s.options.gradient = gradient;
  s.border = s.options.effectiveBorder();
  PhotometricOptions po;
  po.gradient = gradient;
  po.border = s.border;
  Photometric ph(po, s.cam, 320, 240);
  ph.setDesired(greyView(s.image));
  Eigen::VectorXd e;
  ph.interaction(greyView(s.image), s.z, s.L_I, e);
  return s;
}

// The image plus eps times column j of L_I.
std::vector<double> perturbed(const Case& s, int j, double eps) {
  std::vector<double> out(320 * 240);
  Eigen::Index n = 0;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      double I = s.image.at(v, u);
      if (u >= s.border && u < 320 - s.border && v >= s.border && v < 240 - s.border) I += eps * s.L_I(n++, j);
      out[static_cast<std::size_t>(v) * 320 + u] = I;
    }
  return out;
}

void expectColumnNear(const Eigen::VectorXd& fd, const Eigen::VectorXd& an, double rel, const std::string& what) {
  const double scale = an.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 0.0) << what;
  EXPECT_LE((fd - an).cwiseAbs().maxCoeff(), rel * scale) << what;
}

class Exactness : public ::testing::TestWithParam<std::tuple<test::Texture, WindowShape, GradientFilter>> {};

}  // namespace

TEST_P(Exactness, SplineFormDerivativesMatchFiniteDifferences) {
  const auto [tex, window, gradient] = GetParam();
  const Case s = makeCase(tex, window, gradient);
  HistogramGrid cur(s.options, s.cam, 320, 240), des(s.options, s.cam, 320, 240);
  HistogramGrid plus(s.options, s.cam, 320, 240), minus(s.options, s.cam, 320, 240);
  cur.compute(greyView(s.image), s.z);
  des.compute(greyView(s.desired_image), s.z);
  Eigen::VectorXd rho, e;
  RowsX6 Lrho, J;
  matusita(cur, des, rho, &Lrho);
  binResiduals(cur, des, e, &J);

  for (int j = 0; j < 6; ++j) {
    // Keep every pixel well inside its spline interval, and the square roots
    // of near-empty bins in their linear range: |eps L| <= 1e-5 grey levels.
    const double eps = 1e-5 / s.L_I.col(j).cwiseAbs().maxCoeff();
    const auto ip = perturbed(s, j, eps), im = perturbed(s, j, -eps);
    plus.compute(ip.data(), 320, s.z);
    minus.compute(im.data(), 320, s.z);
    const Eigen::MatrixXd dP = (plus.histograms() - minus.histograms()) / (2 * eps);
    const Eigen::VectorXd dp_fd = Eigen::Map<const Eigen::VectorXd>(
        Eigen::MatrixXd(dP.transpose()).data(), dP.size());  // row k*bins + i
    const std::string what = test::name(tex) + " " + toString(window) + " " + toString(gradient) + " axis " +
                             std::to_string(j);
    expectColumnNear(dp_fd, cur.histogramJacobian().col(j), 1e-6, "dp/dr " + what);

    Eigen::VectorXd rp, rm, ep, em;
    matusita(plus, des, rp);
    matusita(minus, des, rm);
    expectColumnNear((rp - rm) / (2 * eps), Lrho.col(j), 1e-6, "L_rho " + what);
    binResiduals(plus, des, ep);
    binResiduals(minus, des, em);
    expectColumnNear((ep - em) / (2 * eps), J.col(j), 1e-6, "bin Jacobian " + what);
  }
}

INSTANTIATE_TEST_SUITE_P(Textures, Exactness,
                         ::testing::Combine(::testing::Values(test::Texture::klimt, test::Texture::procedural),
                                            ::testing::Values(WindowShape::cell, WindowShape::gaussian,
                                                              WindowShape::cos2),
                                            ::testing::Values(GradientFilter::central, GradientFilter::visp7)));

TEST(PhotometricExactness, NormalEquationsMatchTheMaterialisedMatrixAndFiniteDifferences) {
  const test::View view = test::paperView(test::Texture::klimt);
  Vector6d off;
  off << 0.004, -0.003, 0.01, 0.01, -0.008, 0.02;
  const test::Image cur = view.image(poseFromVector(off)), des = view.image();
  const CameraParameters cam{386, 386, 160, 120};
  for (bool at_desired : {true, false}) {
    PhotometricOptions po;
    po.interaction_at_desired = at_desired;
    po.implementation = Implementation::scalar;  // the double reference; simd_parity_test holds SIMD to it
    Photometric ph(po, cam, 320, 240);
    ph.setDesired(greyView(des));
    const NormalEquations ne = ph.normalEquations(greyView(cur), 0.8);
    RowMatrix L;
    Eigen::VectorXd e;
    ph.interaction(greyView(cur), 0.8, L, e);
    ASSERT_EQ(ne.count, L.rows());
    const Matrix6d H = L.transpose() * L;
    const Vector6d g = L.transpose() * e;
    EXPECT_LE((ne.H - H).norm(), 1e-10 * H.norm());
    EXPECT_LE((ne.g - g).norm(), 1e-10 * g.norm());
    EXPECT_NEAR(ne.sum_squared_error, e.squaredNorm(), 1e-9 * e.squaredNorm());
    // g_j and H_jk are the first and second derivatives of |e + sum_j t_j L_j|^2 / 2,
    // the cost the photometric law minimises, along the columns of L. The
    // cost is exactly quadratic, so steps as large as the error itself keep
    // the differences exact and clear of cancellation.
    auto cost = [&](const Vector6d& t) { return 0.5 * (e + L * t).squaredNorm(); };
    for (int j = 0; j < 6; ++j) {
      const double h = e.norm() / L.col(j).norm();
      Vector6d dj = Vector6d::Zero();
      dj(j) = h;
      EXPECT_NEAR((cost(dj) - cost(-dj)) / (2 * h), ne.g(j), 1e-6 * ne.g.norm());
      for (int k = 0; k < 6; ++k) {
        Vector6d dk = Vector6d::Zero();
        dk(k) = e.norm() / L.col(k).norm();
        const double fd = (cost(dj + dk) - cost(dj - dk) - cost(-dj + dk) + cost(-dj - dk)) / (4 * h * dk(k));
        EXPECT_NEAR(fd, ne.H(j, k), 1e-5 * ne.H.norm());
      }
    }
  }
}
