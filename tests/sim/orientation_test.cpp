// Gradient-orientation histograms (docs/derivation.md [orientation-histogram]):
// every histogram sums to one and does not see a gain or an offset; the
// kernel form of its Jacobian follows re-rendered images where the form
// through the image's second derivatives does not; bad input gets a sentence.
#include <gtest/gtest.h>

#include "fidelity_support.hpp"
#include "histvs/error.hpp"
#include "histvs/orientation_servo_feature.hpp"
#include "histvs_sim/scenarios/fidelity.hpp"

using namespace histvs;

namespace {

sim::FidelityReport fidelity(test::Texture texture, JacobianForm form) {
  const test::SimView view = test::simPaperView(texture);
  Vector6d off;
  off << 0.004, -0.003, 0.005, 0.003, 0.002, -0.004;
  const sim::FidelityCase c = test::fidelityCase(view, poseFromVector(off));
  OrientationServoOptions o;
  o.jacobian = form;
  OrientationServoFeature f(o, view.camera, 320, 240);
  OrientationServoFeature::Histograms hs;
  const sim::FidelityReport r = sim::measureHistogramFidelity(
      c,
      [&](const cv::Mat& image, const PreparedDepthView& depth, Eigen::MatrixXd& h, RowsX6& dh) {
        f.compute(greyView(image), depth, 0.8, hs);
        h = hs.h;
        dh = hs.dh;
      },
      o.sqrt_epsilon);
  std::printf("  orientation %s, %s: overall cosine %.3f, norm ratio %.3f (bin residuals %.3f, %.3f)\n",
              toString(form).c_str(), test::name(texture).c_str(), r.overall_dp.cosine, r.overall_dp.norm_ratio,
              r.overall_bins.cosine, r.overall_bins.norm_ratio);
  return r;
}

}  // namespace

TEST(Orientation, TheKernelFormFollowsReRenderedImages) {
  for (test::Texture t : {test::Texture::klimt, test::Texture::procedural}) {
    const sim::FidelityReport r = fidelity(t, JacobianForm::kernel);
    EXPECT_GT(r.overall_bins.cosine, 0.9) << test::name(t);
    EXPECT_NEAR(r.overall_bins.norm_ratio, 1.0, 0.15) << test::name(t);
    for (int j = 0; j < 6; ++j) EXPECT_GT(r.bins[j].cosine, 0.8) << test::name(t) << " axis " << j;
  }
}

TEST(Orientation, TheFormThroughSecondDerivativesDoesNotOnAPhotograph) {
  // The same failure as the intensity feature's spline form
  // (docs/interaction.md): the per-pixel linearisation holds only for
  // motions far below a pixel on a real texture.
  const sim::FidelityReport r = fidelity(test::Texture::klimt, JacobianForm::spline);
  EXPECT_LT(r.overall_bins.cosine, 0.5);
  EXPECT_GT(r.overall_bins.norm_ratio, 3.0);
}

TEST(Orientation, HistogramsSumToOneAndIgnoreGainAndOffset) {
  const test::SimView view = test::simPaperView(test::Texture::klimt);
  const cv::Mat image = view.image();
  // Grey levels squeezed into 30..132: the same image doubled and shifted
  // (20..224) is then exact in 8 bits, its gradients exactly twice as large.
  cv::Mat half, relit;
  image.convertTo(half, CV_8UC1, 0.4, 30);
  half.convertTo(relit, CV_16SC1, 2, -40);
  relit.convertTo(relit, CV_8UC1);
  OrientationServoFeature f({}, view.camera, 320, 240);
  OrientationServoFeature::Histograms a, b;
  f.compute(greyView(half), {}, 0.8, a);
  f.compute(greyView(relit), {}, 0.8, b);
  for (int k = 0; k < a.h.rows(); ++k) EXPECT_NEAR(a.h.row(k).sum(), 1.0, 1e-12);
  EXPECT_LT((a.h - b.h).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((a.dh - b.dh).cwiseAbs().maxCoeff(), 1e-9 * a.dh.cwiseAbs().maxCoeff());
}

// docs/derivation.md [orientation-empty-window]: windows that see no
// gradient (here the left 40% of the view painted uniform) have the empty
// histogram and no Jacobian, the others their histograms, and the servo's
// normal equations stay finite; only an image uniform in every window is
// refused.
TEST(Orientation, AWindowWithoutGradientIsEmptyAndTheOthersSteer) {
  const test::SimView view = test::simPaperView(test::Texture::klimt);
  const cv::Mat image = view.image();
  cv::Mat half = image.clone();
  half(cv::Rect(0, 0, 128, 240)).setTo(cv::Scalar(90));
  OrientationServoFeature f({}, view.camera, 320, 240);
  OrientationServoFeature::Histograms h;
  f.compute(greyView(half), {}, 0.8, h);
  const int bins = static_cast<int>(h.h.cols());
  int empty = 0;
  for (int k = 0; k < h.h.rows(); ++k) {
    const double sum = h.h.row(k).sum();
    const double jacobian = h.dh.middleRows(static_cast<Eigen::Index>(k) * bins, bins).cwiseAbs().sum();
    if (sum == 0) {
      ++empty;
      EXPECT_EQ(jacobian, 0.0) << "window " << k;
    } else {
      EXPECT_NEAR(sum, 1.0, 1e-12) << "window " << k;
      EXPECT_GT(jacobian, 0.0) << "window " << k;
    }
  }
  EXPECT_EQ(empty, 5);  // the first column of the 5 x 5 windows
  f.setDesired({greyView(image), {}, 0.8});
  const NormalEquations ne = f.evaluate({greyView(half), {}, 0.8});
  EXPECT_TRUE(ne.H.allFinite() && ne.g.allFinite());
  EXPECT_GT(ne.H.trace(), 0.0);
  EXPECT_GT(ne.feature_error, 0.0);
}

TEST(Orientation, BadInputGetsASentence) {
  const CameraParameters camera{386, 386, 160, 120};
  OrientationServoOptions o;
  o.bins = 2;
  EXPECT_THROW(OrientationServoFeature(o, camera, 320, 240), InvalidArgument);
  o = {};
  o.window = WindowShape::gaussian;  // the kernel form needs windows that vanish on their border
  try {
    OrientationServoFeature(o, camera, 320, 240);
    ADD_FAILURE() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("cos2"), std::string::npos) << e.what();
  }
  OrientationServoFeature f({}, camera, 320, 240);
  const cv::Mat flat(240, 320, CV_8UC1, cv::Scalar(90));
  OrientationServoFeature::Histograms h;
  try {
    f.compute(greyView(flat), {}, 0.8, h);  // no gradient anywhere
    ADD_FAILURE() << "no exception";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("no gradient in any orientation window"), std::string::npos) << e.what();
  }
  EXPECT_THROW(f.evaluate({greyView(flat), {}, 0.8}), InvalidArgument);   // no desired image yet
}
