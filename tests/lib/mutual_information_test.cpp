// Mutual information (docs/derivation.md section 13): the splines, the bins
// that sum to one, MI's properties, and its derivatives against finite
// differences of the intensities, where they are exact: the image moved
// along a fixed L_I column, I(eps) = I + eps L_I[:, j], whose second
// derivative in eps is zero, so that G is dMI/deps and H (with the exact
// first-order part) is dG/deps.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <vector>

#include "histvs/error.hpp"
#include "histvs/mutual_information.hpp"
#include "histvs_kernels/gradient.hpp"
#include "histvs/histogram_grid.hpp"
#include "planar_view.hpp"

using namespace histvs;

namespace {

TEST(MiSpline, PartitionOfUnityAndDerivativesMatchFiniteDifferences) {
  // Off the knots: 8-bit intensities never land on the quadratic's, where
  // phi'' jumps (Ibar = k + 1/2 needs 2 I (Nc - 1) = 255 (2k + 1), even =
  // odd); the cubic is C^2 across its own.
  for (int order : {3, 4})
    for (double f = 0.03; f < 1.0; f += 0.0625) {
      double sum = 0, d1 = 0, d2 = 0;
      for (int q = 0; q < 4; ++q) {
        const double t = f + 1 - q;
        const kernels::SplineValue s = kernels::bspline(order, t);
        sum += s.phi;
        d1 += s.d1;
        d2 += s.d2;
        const double h = 1e-5;
        const kernels::SplineValue p = kernels::bspline(order, t + h), m = kernels::bspline(order, t - h);
        EXPECT_NEAR(s.d1, (p.phi - m.phi) / (2 * h), 1e-9) << "order " << order << " t " << t;
        EXPECT_NEAR(s.d2, (p.d1 - m.d1) / (2 * h), 1e-6) << "order " << order << " t " << t;
      }
      EXPECT_NEAR(sum, 1.0, 1e-14) << "order " << order << " f " << f;
      EXPECT_NEAR(d1, 0.0, 1e-14);
      EXPECT_NEAR(d2, 0.0, 1e-14);
    }
  EXPECT_EQ(kernels::bspline(4, 2.0).phi, 0.0);
  EXPECT_EQ(kernels::bspline(3, -1.5).phi, 0.0);
}

// A smooth image whose grey levels stay inside [40, 215], so that
// perturbations keep every spline tail inside the bins.
std::vector<std::uint8_t> smoothImage(int w, int h, double phase) {
  std::vector<std::uint8_t> im(static_cast<std::size_t>(w) * h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      im[static_cast<std::size_t>(v) * w + u] = static_cast<std::uint8_t>(
          std::lround(127.5 + 60 * std::sin(u / 6.1 + phase) * std::cos(v / 7.7) + 25 * std::sin((u + 2 * v) / 13.0)));
  return im;
}

// L_I[:, j] of docs/derivation.md [luminance-interaction], from the 8-bit
// image's central-difference gradient, at constant depth z.
std::vector<double> luminanceColumn(const std::vector<std::uint8_t>& im, int w, int h, const CameraParameters& c,
                                    double z, int j) {
  std::vector<double> col(im.size(), 0.0);
  for (int v = 1; v < h - 1; ++v)
    for (int u = 1; u < w - 1; ++u) {
      const kernels::PixelGradient g = kernels::gradientAt(im.data(), w, u, v, kernels::GradientFilter::central);
      const double ix = g.du * c.px, iy = g.dv * c.py, x = (u - c.u0) / c.px, y = (v - c.v0) / c.py;
      const double li[6] = {ix / z, iy / z, -(x * ix + y * iy) / z, -x * y * ix - (1 + y * y) * iy,
                            (1 + x * x) * ix + x * y * iy, -y * ix + x * iy};
      col[static_cast<std::size_t>(v) * w + u] = li[j];
    }
  return col;
}

struct Bench {
  int w = 96, h = 72;
  CameraParameters camera{110, 110, 47.5, 35.5};
  double z = 0.8;
  std::vector<std::uint8_t> desired = smoothImage(96, 72, 0.0), current = smoothImage(96, 72, 0.35);
};

TEST(MutualInformation, BinsSumToOneAndMiIsLargestAtTheGoal) {
  const Bench s;
  for (int order : {3, 4}) {
    MutualInformationOptions o;
    o.spline_order = order;
    o.implementation = Implementation::scalar;
    MutualInformation mi(o, s.camera, s.w, s.h);
    mi.setDesired(GreyView(s.desired.data(), s.w, s.h), {}, s.z);
    const double at_goal = mi.evaluate(GreyView(s.desired.data(), s.w, s.h), {}, s.z).mi;
    EXPECT_NEAR(at_goal, mi.desiredMi(), 1e-12);
    const int nb = kernels::miBinCount(o.bins);
    double total = 0;
    for (int i = 0; i < nb * nb; ++i) total += mi.table()[static_cast<std::size_t>(i)];
    const int b = o.effectiveBorder();
    EXPECT_NEAR(total, static_cast<double>((s.w - 2 * b) * (s.h - 2 * b)), 1e-9) << "order " << order;
    // Smoothed MI need not peak at I = I* for any image (a pattern of more
    // contrast can share more with I*), but it does for a camera moved
    // away from the goal on a real scene.
    const test::View view = test::paperView(test::Texture::klimt);
    const test::Image des = view.image();
    Vector6d off_goal;
    off_goal << 0.01, 0.005, 0.01, 0.5 * M_PI / 180, 0, 0.5 * M_PI / 180;
    const test::Image cur = view.image(poseFromVector(off_goal));
    MutualInformation scene(o, view.camera, 320, 240);
    scene.setDesired(greyView(des), {}, 0.8);
    const double off = scene.evaluate(greyView(cur), {}, 0.8).mi;
    EXPECT_LT(off, scene.desiredMi() - 0.05) << "order " << order;
    EXPECT_GT(off, 0.0);
    // A flat image shares no information with anything.
    const std::vector<std::uint8_t> flat(s.desired.size(), 128);
    EXPECT_NEAR(mi.evaluate(GreyView(flat.data(), s.w, s.h), {}, s.z).mi, 0.0, 1e-12);
  }
}

// Central differences of MI and G along I + eps L_I[:, j] against G_j and
// H[:, j]; returns the largest relative error of H's columns.
double checkAlongLuminance(const Bench& s, MutualInformationOptions o) {
  o.implementation = Implementation::scalar;
  o.hessian = MiHessian::current;
  MutualInformation mi(o, s.camera, s.w, s.h);
  mi.setDesired(GreyView(s.desired.data(), s.w, s.h), {}, s.z);
  const GreyView fixed(s.current.data(), s.w, s.h);
  std::vector<double> base(s.current.begin(), s.current.end()), moved(base.size());
  const MiDerivatives at = mi.evaluate(base.data(), fixed, s.z);
  EXPECT_GT(at.gradient.norm(), 0.0);
  double worst_h = 0;
  for (int j = 0; j < 6; ++j) {
    const std::vector<double> col = luminanceColumn(s.current, s.w, s.h, s.camera, s.z, j);
    double scale = 0;
    for (double c : col) scale = std::max(scale, std::abs(c));
    const double eps = 1e-3 / scale;  // moves no intensity by more than 1e-3 grey levels
    auto at_eps = [&](double e) {
      for (std::size_t i = 0; i < base.size(); ++i) moved[i] = base[i] + e * col[i];
      return mi.evaluate(moved.data(), fixed, s.z);
    };
    const MiDerivatives plus = at_eps(eps), minus = at_eps(-eps);
    const double dmi = (plus.mi - minus.mi) / (2 * eps);
    EXPECT_NEAR(at.gradient(j), dmi, 1e-6 * at.gradient.norm()) << "G(" << j << ")";
    const Vector6d dg = (plus.gradient - minus.gradient) / (2 * eps);
    worst_h = std::max(worst_h, (at.hessian.col(j) - dg).norm() / dg.norm());
  }
  return worst_h;
}

TEST(MutualInformation, GradientAndExactHessianAreTheDerivativesAlongTheIntensities) {
  const Bench s;
  for (int order : {3, 4})
    for (int grid : {1, 2}) {
      MutualInformationOptions o;
      o.spline_order = order;
      o.hessian_form = MiHessianForm::exact;
      o.grid_x = o.grid_y = grid;
      o.window = grid == 1 ? WindowShape::cell : WindowShape::cos2;
      const double err = checkAlongLuminance(s, o);
      std::printf("  order %d grid %d: exact Hessian, largest column error %.2e\n", order, grid, err);
      // The quadratic's phi'' jumps at its knots: pixels crossing one in the
      // step blur its differences.
      EXPECT_LT(err, order == 4 ? 1e-5 : 1e-2) << "order " << order << " grid " << grid;
    }
}

TEST(MutualInformation, PaperHessianIsNotTheDerivativeOfTheGradient) {
  // The paper's first-order part, sum dp dp^T (1/p_ij - 1/p_i), stands in
  // for sum dp dp^T / p_ij - sum_i dp_i dp_i^T / p_i; the check measures by
  // how much it misses dG/deps.
  const Bench s;
  MutualInformationOptions o;
  o.hessian_form = MiHessianForm::paper;
  const double err = checkAlongLuminance(s, o);
  std::printf("  paper Hessian: largest column error %.3f\n", err);
  EXPECT_GT(err, 1e-3);
}

TEST(MutualInformation, DesiredHessianIsNegativeDefinite) {
  const test::View view = test::paperView(test::Texture::klimt);
  const test::Image des = view.image();
  for (MiHessianForm form : {MiHessianForm::paper, MiHessianForm::exact})
    for (int order : {3, 4}) {
      MutualInformationOptions o;
      o.hessian_form = form;
      o.spline_order = order;
      MutualInformation mi(o, view.camera, 320, 240);
      mi.setDesired(greyView(des), {}, 0.8);
      const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(mi.desiredHessian());
      std::printf("  %s order %d: eigenvalues of H* %.3g .. %.3g\n", toString(form).c_str(), order,
                  eig.eigenvalues()(0), eig.eigenvalues()(5));
      EXPECT_LT(eig.eigenvalues()(5), 0.0) << toString(form) << " order " << order;
    }
}

TEST(MutualInformation, KernelFormAgreesWithTheSplineFormOnASmoothImageAndConservesMass) {
  const Bench s;
  MutualInformationOptions o;
  o.window = WindowShape::cos2;
  o.implementation = Implementation::scalar;
  o.hessian = MiHessian::current;
  const GreyView cur(s.current.data(), s.w, s.h);
  MutualInformation spline(o, s.camera, s.w, s.h);
  o.jacobian = JacobianForm::kernel;
  MutualInformation kernel(o, s.camera, s.w, s.h);
  spline.setDesired(GreyView(s.desired.data(), s.w, s.h), {}, s.z);
  kernel.setDesired(GreyView(s.desired.data(), s.w, s.h), {}, s.z);
  // At the goal both are derivatives of the same joint histogram.
  spline.evaluate(GreyView(s.desired.data(), s.w, s.h), {}, s.z);
  kernel.evaluate(GreyView(s.desired.data(), s.w, s.h), {}, s.z);
  const int nb = kernels::miBinCount(o.bins);
  const std::size_t bb = static_cast<std::size_t>(nb) * nb;
  Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>> ds(spline.table().data() + bb,
                                                                                  static_cast<Eigen::Index>(bb), 6);
  Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>> dk(kernel.table().data() + bb,
                                                                                  static_cast<Eigen::Index>(bb), 6);
  for (int j = 0; j < 6; ++j) {
    const double cosine = ds.col(j).dot(dk.col(j)) / (ds.col(j).norm() * dk.col(j).norm());
    const double ratio = dk.col(j).norm() / ds.col(j).norm();
    std::printf("  axis %d: kernel vs spline dp cos %.4f ratio %.4f, mass %.2e\n", j, cosine, ratio,
                std::abs(dk.col(j).sum()) / dk.col(j).cwiseAbs().sum());
    EXPECT_GT(cosine, 0.98) << j;
    EXPECT_NEAR(ratio, 1.0, 0.05) << j;
    EXPECT_LT(std::abs(dk.col(j).sum()), 1e-2 * dk.col(j).cwiseAbs().sum()) << j;
  }
  // And the MI gradients off the goal point the same way.
  const Vector6d gs = spline.evaluate(cur, {}, s.z).gradient, gk = kernel.evaluate(cur, {}, s.z).gradient;
  EXPECT_GT(gs.dot(gk) / (gs.norm() * gk.norm()), 0.95);
}

TEST(MutualInformation, BadInputThrowsWithASentence) {
  const Bench s;
  auto bad = [&](auto edit) {
    MutualInformationOptions o;
    edit(o);
    EXPECT_THROW(MutualInformation(o, s.camera, s.w, s.h), InvalidArgument);
  };
  bad([](MutualInformationOptions& o) { o.bins = 1; });
  bad([](MutualInformationOptions& o) { o.bins = 65; });
  bad([](MutualInformationOptions& o) { o.spline_order = 2; });
  bad([](MutualInformationOptions& o) { o.grid_x = 0; });
  bad([](MutualInformationOptions& o) { o.border = -1; });
  bad([](MutualInformationOptions& o) { o.grid_x = 16; o.border = 30; });
  MutualInformation mi({}, s.camera, s.w, s.h);
  EXPECT_THROW(mi.evaluate(GreyView(s.current.data(), s.w, s.h), {}, s.z), InvalidArgument);  // no desired
  mi.setDesired(GreyView(s.desired.data(), s.w, s.h), {}, s.z);
  EXPECT_THROW(mi.evaluate(GreyView(s.current.data(), s.w - 1, s.h), {}, s.z), InvalidArgument);
  EXPECT_THROW(mi.evaluate(GreyView(s.current.data(), s.w, s.h), {}, -1.0), InvalidArgument);
  // MI reads prepared maps only (prepared_depth.hpp): one of another size is refused.
  const std::vector<float> depth((s.w - 2) * s.h, 0.8f);
  std::vector<float> prepared, scratch;
  const PreparedDepthView small = prepareDepthMap(DepthView(depth.data(), s.w - 2, s.h), {}, 1, prepared, scratch);
  EXPECT_THROW(mi.evaluate(GreyView(s.current.data(), s.w, s.h), small, s.z), InvalidArgument);
  try {
    MutualInformationOptions o;
    o.spline_order = 5;
    o.validate();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("order"), std::string::npos) << e.what();
  }
}

}  // namespace
