#include "histvs/zncc_servo_feature.hpp"

#include <cmath>

#include "histvs/error.hpp"
#include "histvs/window_layout.hpp"

namespace histvs {

void ZnccServoOptions::validate() const {
  if (tiles_x < 1 || tiles_x > 32) detail::fail("ZNCC tiles_x must be in 1..32, got ", tiles_x, ".");
  if (tiles_y < 1 || tiles_y > 32) detail::fail("ZNCC tiles_y must be in 1..32, got ", tiles_y, ".");
  if (border < kernels::gradientRadius(gradient))
    detail::fail("ZNCC border must be at least the gradient filter's reach (", kernels::gradientRadius(gradient),
                 "), got ", border, ".");
  if (!(std::isfinite(min_sigma) && min_sigma > 0))
    detail::fail("ZNCC min_sigma must be finite and positive, got ", min_sigma, ".");
  if (!(0 <= valid_low && valid_low < valid_high && valid_high <= 255))
    detail::fail("ZNCC needs 0 <= valid_low < valid_high <= 255, got ", valid_low, " and ", valid_high, ".");
}

ZnccServoFeature::ZnccServoFeature(const ZnccServoOptions& options, const CameraParameters& camera, int width,
                                   int height)
    : options_((options.validate(), options)),
      camera_(camera),
      width_(width),
      height_(height),
      depth_(options.depth, widenedToReach(options.depth_edges, kernels::gradientRadius(options.gradient))) {
  camera_.validate();
  const int inner_w = width - 2 * options_.border, inner_h = height - 2 * options_.border;
  if (inner_w < 4 * options_.tiles_x || inner_h < 4 * options_.tiles_y)
    detail::fail("The ZNCC tiles (", options_.tiles_x, " x ", options_.tiles_y, ", border ", options_.border,
                 ") do not fit a ", width, " x ", height, " image: each tile needs at least 4 x 4 pixels.");
  const WindowLayout layout(width, height, options_.border, options_.tiles_x, options_.tiles_y, WindowShape::cell, 0.5);
  for (const kernels::Window& w : layout.windows()) tiles_.push_back({w.u_begin, w.u_end, w.v_begin, w.v_end});
  sums_.assign(tiles_.size() * kernels::kZnccSums, 0.0);
  desired_.assign(static_cast<std::size_t>(width) * height, 0);
}

void ZnccServoFeature::setDesired(const Frame& desired) {
  const GreyView& im = desired.image;
  if (im.empty() || im.width != width_ || im.height != height_)
    detail::fail("The ZNCC feature expects ", width_, " x ", height_, " images, got ", im.width, " x ", im.height,
                 ".");
  depth_.setDesired(desired);
  for (int v = 0; v < height_; ++v)
    for (int u = 0; u < width_; ++u) desired_[static_cast<std::size_t>(v) * width_ + u] = im(u, v);
}

NormalEquations ZnccServoFeature::evaluate(const Frame& frame) {
  const GreyView& im = frame.image;
  if (im.empty() || im.width != width_ || im.height != height_)
    detail::fail("The ZNCC feature expects ", width_, " x ", height_, " images, got ", im.width, " x ", im.height,
                 ".");
  kernels::ZnccPassInput in;
  const kernels::GreyImage desired{desired_.data(), width_, height_, width_};
  in.current = toKernel(im);
  in.desired = desired;
  in.gradient_image = options_.interaction_at_desired ? desired : toKernel(im);
  in.valid_low = options_.valid_low;
  in.valid_high = options_.valid_high;
  in.plane = options_.plane;
  const DepthView depth = (options_.interaction_at_desired ? depth_.desired() : depth_.select(frame)).view();
  in.depth = {depth.data, depth.stride, frame.constant_z};
  in.camera = camera_.intrinsics();
  in.gradient = options_.gradient;
  in.tiles = tiles_.data();
  in.tile_count = static_cast<int>(tiles_.size());
  if (options_.implementation == Implementation::simd)
    kernels::znccPass(in, sums_.data());
  else
    kernels::znccPassScalar(in, sums_.data());

  // docs/derivation.md [zncc-normal-equations], per tile, over its valid
  // pixels. Q removes the span of the basis (1, or 1, u', v'); with
  // G = basis^T basis and a_X = basis^T X, Q X . Q Y = X . Y - a_X^T G^-1 a_Y.
  // n = Q I / sigma and n* = Q D / sigma*, so n.n = n*.n* = N.
  using Basis = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
  using BasisL = Eigen::Matrix<double, Eigen::Dynamic, 6, 0, 3, 6>;
  const int k = options_.plane ? 3 : 1;
  NormalEquations ne;
  active_ = 0;
  double error = 0, count = 0;
  for (std::size_t t = 0; t < tiles_.size(); ++t) {
    const double* s = sums_.data() + t * kernels::kZnccSums;
    const double N = s[kernels::kZnccCount];
    if (N < 16) continue;
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3> G(k, k);
    Basis aI(k), aD(k);
    BasisL aL(k, 6);
    G(0, 0) = N;
    aI(0) = s[kernels::kZnccSumI];
    aD(0) = s[kernels::kZnccSumD];
    for (int a = 0; a < 6; ++a) aL(0, a) = s[kernels::kZnccSumL + a];
    if (options_.plane) {
      G(0, 1) = G(1, 0) = s[kernels::kZnccSumU];
      G(0, 2) = G(2, 0) = s[kernels::kZnccSumV];
      G(1, 1) = s[kernels::kZnccSumUU];
      G(1, 2) = G(2, 1) = s[kernels::kZnccSumUV];
      G(2, 2) = s[kernels::kZnccSumVV];
      aI(1) = s[kernels::kZnccSumUI];
      aI(2) = s[kernels::kZnccSumVI];
      aD(1) = s[kernels::kZnccSumUD];
      aD(2) = s[kernels::kZnccSumVD];
      for (int a = 0; a < 6; ++a) {
        aL(1, a) = s[kernels::kZnccSumUL + a];
        aL(2, a) = s[kernels::kZnccSumVL + a];
      }
    }
    const auto solve = G.ldlt();
    const Basis gI = solve.solve(aI), gD = solve.solve(aD);
    const double qii = s[kernels::kZnccSumII] - aI.dot(gI), qdd = s[kernels::kZnccSumDD] - aD.dot(gD);
    const double qid = s[kernels::kZnccSumID] - aI.dot(gD);
    const double sigma = std::sqrt(std::max(0.0, qii / N)), sigma_d = std::sqrt(std::max(0.0, qdd / N));
    if (sigma < options_.min_sigma || sigma_d < options_.min_sigma) continue;
    ++active_;
    Vector6d IL, DL;
    for (int a = 0; a < 6; ++a) {
      IL(a) = s[kernels::kZnccSumIL + a];
      DL(a) = s[kernels::kZnccSumDL + a];
    }
    Matrix6d LL;
    int m = kernels::kZnccSumLL;
    for (int a = 0; a < 6; ++a)
      for (int b = a; b < 6; ++b, ++m) LL(a, b) = LL(b, a) = s[m];
    const double n_nd = qid / (sigma * sigma_d);                    // n . n*
    const Vector6d nL = (IL - aL.transpose() * gI) / sigma;         // n . L
    const Vector6d ndL = (DL - aL.transpose() * gD) / sigma_d;      // n* . L
    const Matrix6d LQL = LL - aL.transpose() * solve.solve(aL);     // (Q L)^T (Q L)
    // The interaction's tile: the current image's (n, sigma) or the desired one's (n*, sigma*).
    const Vector6d c = (options_.interaction_at_desired ? ndL : nL) / N;
    const double sj = options_.interaction_at_desired ? sigma_d : sigma;
    ne.H += (LQL - N * c * c.transpose()) / (sj * sj);
    if (options_.interaction_at_desired)
      ne.g += (nL - ndL - c * (n_nd - N)) / sj;
    else
      ne.g += (c * n_nd - ndL) / sj;
    error += 2 * (N - n_nd);  // sum (n - n*)^2
    count += N;
  }
  ne.sum_squared_error = error;
  ne.count = static_cast<long>(count);
  ne.feature_error = count > 0 ? error / count : 0.0;
  return ne;
}

}  // namespace histvs
