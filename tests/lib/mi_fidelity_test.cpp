// MI's derivatives against what camera motion really does: central finite
// differences of images re-rendered at poses r +- h along each axis of the
// paper-6dof scene (h moves the image by 4 pixels on average, as
// docs/interaction.md does for the histogram feature). Printed: per axis and
// overall cosine / norm ratio of dp_ij/dr against the differences of p_ij,
// of G against the differences of MI, and of each Hessian against the
// differences of G. docs/peers.md holds the figures; the bounds sit a
// margin below them.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>


#include "histvs/mutual_information.hpp"
#include "histvs_kernels/gaussian_blur.hpp"
#include "histvs/histogram_grid.hpp"
#include "planar_view.hpp"

using namespace histvs;

namespace {

struct Agreement {
  double cosine = 0, ratio = 0;
};

Agreement agree(const Eigen::VectorXd& analytic, const Eigen::VectorXd& fd) {
  const double na = analytic.norm(), nf = fd.norm();
  return {na > 0 && nf > 0 ? analytic.dot(fd) / (na * nf) : 0.0, nf > 0 ? na / nf : 0.0};
}

// Steps moving the image by `pixels` on average (tz and wz move pixels in
// proportion to their distance from the centre).
std::array<double, 6> steps(const test::View& v, double pixels) {
  double r = 0;
  for (int y = 0; y < v.height; ++y)
    for (int x = 0; x < v.width; ++x) r += std::hypot(x - v.camera.u0, y - v.camera.v0);
  r /= v.width * v.height;
  const double f = 0.5 * (v.camera.px + v.camera.py), z = v.distance;
  return {pixels * z / f, pixels * z / f, pixels * z / r, pixels / f, pixels / f, pixels / r};
}

struct MiFidelity {
  std::array<Agreement, 6> dp;
  Agreement dp_overall, gradient;
  Agreement hessian_desired, hessian_current_paper, hessian_current_exact;
};

Eigen::VectorXd histogram(const MutualInformation& mi) {
  const int nb = kernels::miBinCount(mi.options().bins);
  const std::size_t bb = static_cast<std::size_t>(nb) * nb, stride = kernels::jointTableStride(mi.options().bins);
  Eigen::VectorXd p(static_cast<Eigen::Index>(bb * mi.windowCount()));
  for (int k = 0; k < mi.windowCount(); ++k) {
    const double* P = mi.table().data() + stride * k;
    double total = 0;
    for (std::size_t i = 0; i < bb; ++i) total += P[i];
    for (std::size_t i = 0; i < bb; ++i) p(static_cast<Eigen::Index>(bb * k + i)) = P[i] / total;
  }
  return p;
}

Eigen::MatrixXd histogramJacobian(const MutualInformation& mi) {
  const int nb = kernels::miBinCount(mi.options().bins);
  const std::size_t bb = static_cast<std::size_t>(nb) * nb, stride = kernels::jointTableStride(mi.options().bins);
  Eigen::MatrixXd d(static_cast<Eigen::Index>(bb * mi.windowCount()), 6);
  for (int k = 0; k < mi.windowCount(); ++k) {
    const double* P = mi.table().data() + stride * k;
    double total = 0;
    for (std::size_t i = 0; i < bb; ++i) total += P[i];
    for (std::size_t i = 0; i < bb; ++i)
      for (int j = 0; j < 6; ++j) d(static_cast<Eigen::Index>(bb * k + i), j) = P[bb + 6 * i + j] / total;
  }
  return d;
}

// The view at cdMc, Gaussian-filtered with sigma `blur` px when positive
// (the pre-filter of mi-coarse-to-fine's first stage, with its kernel).
test::Image render(const test::View& view, const Pose& cdMc, double blur) {
  test::Image image = view.image(cdMc);
  if (blur <= 0) return image;
  test::Image out(image.cols, image.rows);
  std::vector<float> scratch(image.pixels.size());
  kernels::gaussianBlur(toKernel(image.view()), kernels::gaussianTaps(blur), scratch.data(), out.pixels.data(),
                        out.cols);
  return out;
}

MiFidelity measure(test::Texture t, MutualInformationOptions o, const Pose& at, double blur = 0) {
  const test::View view = test::paperView(t);
  o.hessian = MiHessian::desired;
  MutualInformation mi(o, view.camera, view.width, view.height);
  const test::Image des = render(view, Pose::Identity(), blur), cur = render(view, at, blur);
  mi.setDesired(greyView(des), {}, view.distance);
  const Matrix6d h_desired = mi.desiredHessian();
  const MiDerivatives here = mi.evaluate(greyView(cur), {}, view.distance);
  const Eigen::MatrixXd dp = histogramJacobian(mi);
  MutualInformationOptions oc = o;
  oc.hessian = MiHessian::current;
  oc.hessian_form = MiHessianForm::paper;
  MutualInformation paper(oc, view.camera, view.width, view.height);
  oc.hessian_form = MiHessianForm::exact;
  MutualInformation exact(oc, view.camera, view.width, view.height);
  paper.setDesired(greyView(des), {}, view.distance);
  exact.setDesired(greyView(des), {}, view.distance);
  const Matrix6d h_paper = paper.evaluate(greyView(cur), {}, view.distance).hessian;
  const Matrix6d h_exact = exact.evaluate(greyView(cur), {}, view.distance).hessian;

  const std::array<double, 6> h = steps(view, 4);
  Eigen::MatrixXd An(dp.rows(), 6), Fd(dp.rows(), 6);
  Vector6d g_an, g_fd;
  Matrix6d hd_an, hp_an, he_an, h_fd;
  MiFidelity rep;
  for (int j = 0; j < 6; ++j) {
    Vector6d xi = Vector6d::Zero();
    xi(j) = h[j];
    const test::Image plus = render(view, at * expSE3(xi), blur), minus = render(view, at * expSE3(-xi), blur);
    const MiDerivatives dplus = mi.evaluate(greyView(plus), {}, view.distance);
    const Eigen::VectorXd pp = histogram(mi);
    const MiDerivatives dminus = mi.evaluate(greyView(minus), {}, view.distance);
    const Eigen::VectorXd pm = histogram(mi);
    Fd.col(j) = (pp - pm) / 2;
    An.col(j) = dp.col(j) * h[j];
    rep.dp[j] = agree(An.col(j), Fd.col(j));
    g_fd(j) = (dplus.mi - dminus.mi) / 2;
    g_an(j) = here.gradient(j) * h[j];
    h_fd.col(j) = (dplus.gradient - dminus.gradient) / 2;
    hd_an.col(j) = h_desired.col(j) * h[j];
    hp_an.col(j) = h_paper.col(j) * h[j];
    he_an.col(j) = h_exact.col(j) * h[j];
  }
  // The gradient's rows scaled by the steps too, so that every axis weighs alike.
  for (int i = 0; i < 6; ++i) {
    h_fd.row(i) *= h[i];
    hd_an.row(i) *= h[i];
    hp_an.row(i) *= h[i];
    he_an.row(i) *= h[i];
  }
  auto flat = [](const Eigen::MatrixXd& m) { return Eigen::Map<const Eigen::VectorXd>(m.data(), m.size()); };
  rep.dp_overall = agree(flat(An), flat(Fd));
  rep.gradient = agree(g_an, g_fd);
  rep.hessian_desired = agree(flat(hd_an), flat(h_fd));
  rep.hessian_current_paper = agree(flat(hp_an), flat(h_fd));
  rep.hessian_current_exact = agree(flat(he_an), flat(h_fd));
  std::printf("  %-10s blur %.0f %-6s %dx%d %-4s order %d bins %d %s | dp cos/ratio per axis:", test::name(t).c_str(),
              blur, toString(o.jacobian).c_str(), o.grid_x, o.grid_y, toString(o.window).c_str(), o.spline_order, o.bins,
              at.isApprox(Pose::Identity()) ? "goal    " : "off-goal");
  for (const Agreement& a : rep.dp) std::printf(" %.2f/%.2f", a.cosine, a.ratio);
  std::printf(" | dp %.3f/%.2f | G %.3f/%.2f | H desired %.3f/%.2f, current paper %.3f/%.2f, exact %.3f/%.2f\n",
              rep.dp_overall.cosine, rep.dp_overall.ratio, rep.gradient.cosine, rep.gradient.ratio,
              rep.hessian_desired.cosine, rep.hessian_desired.ratio, rep.hessian_current_paper.cosine,
              rep.hessian_current_paper.ratio, rep.hessian_current_exact.cosine, rep.hessian_current_exact.ratio);
  return rep;
}

// A pose off the goal, where G is not zero: 3 cm / 2 deg, the range the
// studies start from.
Pose offPose() {
  Vector6d r;
  r << 0.02, -0.015, 0.015, 1.2 * M_PI / 180, -1.0 * M_PI / 180, 1.0 * M_PI / 180;
  return poseFromVector(r);
}

TEST(MiFidelity, PaperFormAgainstTheRenderedImages) {
  for (test::Texture t : {test::Texture::klimt, test::Texture::procedural})
    for (int order : {3, 4})
      for (const Pose& at : {Pose::Identity(), offPose()}) {
        MutualInformationOptions o;
        o.spline_order = order;
        const MiFidelity r = measure(t, o, at);
        const bool goal = at.isApprox(Pose::Identity());
        if (t == test::Texture::procedural && goal) {
          // Gradients small against a bin: every derivative follows the images.
          EXPECT_GT(r.dp_overall.cosine, 0.98);
          EXPECT_NEAR(r.dp_overall.ratio, 1.05, 0.1);
          EXPECT_GT(r.hessian_desired.cosine, 0.98);
          EXPECT_NEAR(r.hessian_desired.ratio, 1.0, 0.15);
        } else if (t == test::Texture::procedural) {
          EXPECT_GT(r.dp_overall.cosine, 0.98);
          EXPECT_GT(r.gradient.cosine, 0.97);
          EXPECT_NEAR(r.gradient.ratio, 1.0, 0.1);
        } else if (goal) {
          // Klimt: the Hessian is the curvature of MI's sub-pixel peak, some
          // 30 times that over the 4-pixel steps: the paper's Newton step is
          // that much too short on this texture.
          EXPECT_GT(r.dp_overall.cosine, 0.55);
          EXPECT_GT(r.hessian_desired.cosine, 0.85);
          EXPECT_GT(r.hessian_desired.ratio, 10.0);
        } else {
          // Off the goal G keeps its direction (cos 0.93).
          EXPECT_GT(r.dp_overall.cosine, 0.55);
          EXPECT_GT(r.gradient.cosine, 0.85);
        }
      }
}

TEST(MiFidelity, APrefilterBringsTheHessianToTheMotionOnKlimt) {
  // mi-coarse-to-fine's first stage: blurred with sigma 3 px, MI's peak
  // widens and the Hessian at the goal comes within a small factor of the
  // curvature the 4-pixel steps see (30 times without).
  const MiFidelity r = measure(test::Texture::klimt, {}, Pose::Identity(), 3);
  EXPECT_GT(r.hessian_desired.cosine, 0.95);
  EXPECT_LT(r.hessian_desired.ratio, 3.0);
  const MiFidelity off = measure(test::Texture::klimt, {}, offPose(), 3);
  EXPECT_GT(off.gradient.cosine, 0.95);
}

TEST(MiFidelity, KernelFormIsNoCloserThanTheSplineForm) {
  // On the same cos^2 windows. The kernel form trades the current image's
  // gradient for the desired image's, as rough on Klimt: no gain there, and
  // both exact on the smooth texture.
  for (test::Texture t : {test::Texture::klimt, test::Texture::procedural})
    for (int grid : {1, 3}) {
      MutualInformationOptions o;
      o.window = WindowShape::cos2;
      o.grid_x = o.grid_y = grid;
      const MiFidelity spline = measure(t, o, offPose());
      o.jacobian = JacobianForm::kernel;
      const MiFidelity kernel = measure(t, o, offPose());
      if (t == test::Texture::procedural) {
        EXPECT_GT(kernel.dp_overall.cosine, 0.98);
        EXPECT_GT(kernel.gradient.cosine, 0.97);
      } else {
        // What the law uses, G: the kernel form's points further off and is
        // about twice too long (dp alone is mixed: 0.61 against 0.50 on one
        // window, 0.55 against 0.59 on 3 x 3).
        EXPECT_LT(kernel.gradient.cosine, spline.gradient.cosine) << "grid " << grid;
        EXPECT_GT(std::abs(std::log(kernel.gradient.ratio)), std::abs(std::log(spline.gradient.ratio)))
            << "grid " << grid;
      }
    }
}

}  // namespace
