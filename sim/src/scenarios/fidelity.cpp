#include "histvs_sim/scenarios/fidelity.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "histvs/error.hpp"
#include "histvs/matusita.hpp"
#include "histvs/opencv_interop.hpp"
#include "histvs_sim/plant/simulated_plant.hpp"

namespace histvs::sim {

namespace {

struct Views {
  const FidelityCase& c;
  Pose cdMo;
  Rendering r;
  // The features' own depth selection, edge rule and all.
  DepthSelector selector;

  Views(const FidelityCase& fc, const DepthEdgeOptions& edges) : c(fc), selector(fc.depth, edges) {
    if (!c.renderer) detail::fail("The fidelity case has no renderer.");
    Vector6d d;
    d << 0, 0, fc.distance_m, 0, 0, 0;
    cdMo = poseFromVector(d);
    if (c.depth == DepthMode::desired) {
      cv::Mat image, depth;
      render(Pose::Identity(), image, depth);
      selector.setDesired(Frame{greyView(image), depthView(depth), fc.distance_m});
    }
  }
  // Image and depth of the camera at cdMc; the image pre-filtered.
  void render(const Pose& cdMc, cv::Mat& image, cv::Mat& depth) {
    c.renderer->render(cdMc.inverse() * cdMo, c.camera, c.width, c.height, r);
    markNothingSeen(r);
    prefilter(r.image, image);
    depth = r.depth.clone();
  }
  // The same with the colour planes of the last render (empty when grey).
  void render(const Pose& cdMc, cv::Mat& image, cv::Mat& depth, std::array<cv::Mat, 3>& colour) {
    render(cdMc, image, depth);
    for (std::size_t k = 0; k < 3; ++k) {
      if (r.colour[k].empty())
        colour[k].release();
      else
        prefilter(r.colour[k], colour[k]);
    }
  }
  void prefilter(const cv::Mat& in, cv::Mat& out) const {
    if (c.prefilter_sigma > 0)
      cv::GaussianBlur(in, out, cv::Size(0, 0), c.prefilter_sigma, c.prefilter_sigma, cv::BORDER_REPLICATE);
    else
      out = in.clone();
  }
  // The depth the mode gives the feature at a view whose own depth is
  // `depth`: empty for constant Z; valid until the next call.
  PreparedDepthView depthFor(const cv::Mat& image, const cv::Mat& depth) {
    return selector.select(Frame{greyView(image), depthView(depth), c.distance_m});
  }
  void compute(HistogramGrid& g, const Pose& cdMc) {
    cv::Mat image, depth;
    render(cdMc, image, depth);
    const PreparedDepthView z = depthFor(image, depth);
    if (z.empty())
      g.compute(greyView(image), c.distance_m);
    else
      g.compute(greyView(image), z);
  }
};

AxisFidelity compare(const Eigen::VectorXd& analytic, const Eigen::VectorXd& fd) {
  const double na = analytic.norm(), nf = fd.norm();
  return {na > 0 && nf > 0 ? analytic.dot(fd) / (na * nf) : 0.0, nf > 0 ? na / nf : 0.0};
}

// Steps that move the image by about `pixels` on average: translations
// parallel to the image and rotations about x, y shift every pixel alike;
// tz and wz move pixels in proportion to their distance from the centre.
std::array<double, 6> steps(const FidelityCase& c) {
  double r = 0;
  for (int v = 0; v < c.height; ++v)
    for (int u = 0; u < c.width; ++u) r += std::hypot(u - c.camera.u0, v - c.camera.v0);
  r /= static_cast<double>(c.width) * c.height;
  const double f = 0.5 * (c.camera.px + c.camera.py), m = c.step_pixels, z = c.distance_m;
  return {m * z / f, m * z / f, m * z / r, m / f, m / f, m / r};
}

}  // namespace

FidelityReport measureFidelity(const FidelityCase& c, const HistogramGridOptions& options) {
  Views views(c, c.depth_edges);
  HistogramGrid at(options, c.camera, c.width, c.height), des(options, c.camera, c.width, c.height);
  HistogramGrid plus(options, c.camera, c.width, c.height), minus(options, c.camera, c.width, c.height);
  views.compute(at, c.cdMc);
  views.compute(des, Pose::Identity());
  Eigen::VectorXd e, ep, em;
  RowsX6 J;
  binResiduals(at, des, e, &J);
  const std::array<double, 6> h = steps(c);
  const Eigen::Index rows = at.histogramJacobian().rows();
  Eigen::MatrixXd An(rows, 6), Fd(rows, 6), Bn(rows, 6), Bf(rows, 6);
  FidelityReport rep;
  for (int j = 0; j < 6; ++j) {
    Vector6d xi = Vector6d::Zero();
    xi(j) = h[j];
    views.compute(plus, c.cdMc * expSE3(xi));
    views.compute(minus, c.cdMc * expSE3(-xi));
    const Eigen::MatrixXd dP = (plus.histograms() - minus.histograms()) / (2 * h[j]);
    const Eigen::MatrixXd dPt = dP.transpose();
    Fd.col(j) = Eigen::Map<const Eigen::VectorXd>(dPt.data(), dPt.size()) * h[j];
    An.col(j) = at.histogramJacobian().col(j) * h[j];
    binResiduals(plus, des, ep);
    binResiduals(minus, des, em);
    Bf.col(j) = (ep - em) / 2;
    Bn.col(j) = J.col(j) * h[j];
    rep.dp[j] = compare(An.col(j), Fd.col(j));
    rep.bins[j] = compare(Bn.col(j), Bf.col(j));
  }
  auto flat = [](const Eigen::MatrixXd& m) { return Eigen::Map<const Eigen::VectorXd>(m.data(), m.size()); };
  rep.overall_dp = compare(flat(An), flat(Fd));
  rep.overall_bins = compare(flat(Bn), flat(Bf));
  return rep;
}

namespace {

// Histograms h and Jacobian dh of the view at cdMc.
using HistogramsAt = std::function<void(const Pose& cdMc, Eigen::MatrixXd& h, RowsX6& dh)>;

FidelityReport histogramFidelity(const FidelityCase& c, const HistogramsAt& at, double eps) {
  Eigen::MatrixXd h0, hd, hp, hm;
  RowsX6 dh0, unused;
  at(c.cdMc, h0, dh0);
  at(Pose::Identity(), hd, unused);
  Eigen::VectorXd e, ep, em;
  RowsX6 J;
  binResiduals(h0, hd, eps, e, &dh0, &h0, &J);
  const std::array<double, 6> h = steps(c);
  const Eigen::Index rows = dh0.rows();
  Eigen::MatrixXd An(rows, 6), Fd(rows, 6), Bn(rows, 6), Bf(rows, 6);
  FidelityReport rep;
  for (int j = 0; j < 6; ++j) {
    Vector6d xi = Vector6d::Zero();
    xi(j) = h[j];
    at(c.cdMc * expSE3(xi), hp, unused);
    at(c.cdMc * expSE3(-xi), hm, unused);
    const Eigen::MatrixXd dPt = ((hp - hm) / 2).transpose();
    Fd.col(j) = Eigen::Map<const Eigen::VectorXd>(dPt.data(), dPt.size());
    An.col(j) = dh0.col(j) * h[j];
    binResiduals(hp, hd, eps, ep);
    binResiduals(hm, hd, eps, em);
    Bf.col(j) = (ep - em) / 2;
    Bn.col(j) = J.col(j) * h[j];
    rep.dp[j] = compare(An.col(j), Fd.col(j));
    rep.bins[j] = compare(Bn.col(j), Bf.col(j));
  }
  auto flat = [](const Eigen::MatrixXd& m) { return Eigen::Map<const Eigen::VectorXd>(m.data(), m.size()); };
  rep.overall_dp = compare(flat(An), flat(Fd));
  rep.overall_bins = compare(flat(Bn), flat(Bf));
  return rep;
}

}  // namespace

FidelityReport measureHistogramFidelity(const FidelityCase& c, const HistogramFunction& compute, double eps,
                                        const DepthEdgeOptions& edges) {
  Views views(c, edges);
  return histogramFidelity(
      c,
      [&](const Pose& cdMc, Eigen::MatrixXd& h, RowsX6& dh) {
        cv::Mat image, depth;
        views.render(cdMc, image, depth);
        compute(image, views.depthFor(image, depth), h, dh);
      },
      eps);
}

FidelityReport measureFrameHistogramFidelity(const FidelityCase& c, const FrameHistogramFunction& compute, double eps,
                                             const DepthEdgeOptions& edges) {
  Views views(c, edges);
  return histogramFidelity(
      c,
      [&](const Pose& cdMc, Eigen::MatrixXd& h, RowsX6& dh) {
        cv::Mat image, depth;
        std::array<cv::Mat, 3> colour;
        views.render(cdMc, image, depth, colour);
        Frame f{greyView(image), depthView(depth), c.distance_m};
        if (!colour[0].empty())
          for (std::size_t k = 0; k < 3; ++k) f.colour[k] = greyView(colour[k]);
        compute(f, views.depthFor(image, depth), h, dh);
      },
      eps);
}

PhotometricFidelity measurePhotometricFidelity(const FidelityCase& c, const PhotometricOptions& options) {
  PhotometricOptions o = options;
  o.interaction_at_desired = false;  // L at cdMc itself
  // As the photometric feature prepares its maps.
  Views views(c, widenedToReach(c.depth_edges, kernels::gradientRadius(o.gradient)));
  Photometric feature(o, c.camera, c.width, c.height);
  cv::Mat image, depth, plus, minus, unused;
  views.render(c.cdMc, image, depth);
  feature.setDesired(greyView(image));
  Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> L, scratch;
  Eigen::VectorXd e, ep, em;
  const PreparedDepthView z = views.depthFor(image, depth);
  if (z.empty())
    feature.interaction(greyView(image), c.distance_m, L, e);
  else
    feature.interaction(greyView(image), z, L, e);
  const std::array<double, 6> h = steps(c);
  Eigen::MatrixXd An(L.rows(), 6), Fd(L.rows(), 6);
  PhotometricFidelity rep;
  for (int j = 0; j < 6; ++j) {
    Vector6d xi = Vector6d::Zero();
    xi(j) = h[j];
    // e = I - I* with I* the image at cdMc: the rows are the images' own
    // values in the same raster order as L.
    views.render(c.cdMc * expSE3(xi), plus, unused);
    feature.interaction(greyView(plus), c.distance_m, scratch, ep);
    views.render(c.cdMc * expSE3(-xi), minus, unused);
    feature.interaction(greyView(minus), c.distance_m, scratch, em);
    Fd.col(j) = (ep - em) / 2;
    An.col(j) = L.col(j) * h[j];
    rep.axis[j] = compare(An.col(j), Fd.col(j));
  }
  auto flat = [](const Eigen::MatrixXd& m) { return Eigen::Map<const Eigen::VectorXd>(m.data(), m.size()); };
  rep.overall = compare(flat(An), flat(Fd));
  return rep;
}

}  // namespace histvs::sim
