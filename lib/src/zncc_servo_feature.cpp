#include "histvs/zncc_servo_feature.hpp"

#include <algorithm>
#include <cmath>

#include "histvs/error.hpp"
#include "histvs/window_layout.hpp"
#include "robust_windows.hpp"
#include "option_fields.hpp"

namespace histvs {

void ZnccServoOptions::validate() const {
  fields::checkRanges(*this);
  if (border < kernels::gradientRadius(gradient))
    detail::fail("ZNCC border must be at least the gradient filter's reach (", kernels::gradientRadius(gradient),
                 "), got ", border, ".");
  if (!(0 <= valid_low && valid_low < valid_high && valid_high <= 255))
    detail::fail("ZNCC needs 0 <= valid_low < valid_high <= 255, got ", valid_low, " and ", valid_high, ".");
  if (robust && valid_low < 1)
    detail::fail("The robust ZNCC leaves a pixel out by setting it to 0, below valid_low, so it needs valid_low >= 1; "
                 "got ", valid_low, ".");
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
  tile_H_.resize(tiles_.size());
  tile_g_.resize(tiles_.size());
  tile_fit_.resize(tiles_.size());
  tile_index_.reserve(tiles_.size());
  if (options_.robust) {
    masked_.assign(static_cast<std::size_t>(width) * height, 0);
    residual_.reserve(static_cast<std::size_t>(width) * height);
    residual_pixel_.reserve(residual_.capacity());
    scratch_pixels_.reserve(residual_.capacity());
  }
  tile_error_.reserve(tiles_.size());
  tile_count_.reserve(tiles_.size());
  distance_.reserve(tiles_.size());
  scratch_.reserve(tiles_.size());
  weight_.reserve(tiles_.size());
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

void ZnccServoFeature::tileEquations() {
  // docs/derivation.md [zncc-normal-equations], per tile, over its valid
  // pixels. Q removes the span of the basis (1, or 1, u', v'); with
  // G = basis^T basis and a_X = basis^T X, Q X . Q Y = X . Y - a_X^T G^-1 a_Y.
  // n = Q I / sigma and n* = Q D / sigma*, so n.n = n*.n* = N.
  using Basis = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
  using BasisL = Eigen::Matrix<double, Eigen::Dynamic, 6, 0, 3, 6>;
  const int k = options_.plane ? 3 : 1;
  tile_error_.clear();
  tile_count_.clear();
  tile_index_.clear();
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
    const std::size_t a_t = tile_error_.size();
    // The fit a + b u' + c v' of each image and its spread, for the pixel residuals of [robust-tile-pixels].
    TileFit& fit = tile_fit_[a_t];
    fit.current.setZero();
    fit.desired.setZero();
    fit.current.head(k) = gI;
    fit.desired.head(k) = gD;
    fit.sigma = sigma;
    fit.sigma_desired = sigma_d;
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
    tile_H_[a_t] = (LQL - N * c * c.transpose()) / (sj * sj);
    if (options_.interaction_at_desired)
      tile_g_[a_t] = (nL - ndL - c * (n_nd - N)) / sj;
    else
      tile_g_[a_t] = (c * n_nd - ndL) / sj;
    tile_error_.push_back(2 * (N - n_nd));  // |n - n*|^2
    tile_count_.push_back(N);
    tile_index_.push_back(static_cast<int>(t));
  }
}

void ZnccServoFeature::maskOutlyingPixels(const GreyView& im) {
  // [robust-tile-pixels]: each valid pixel's residual n - n*, in the desired
  // image's grey levels, against the median and MAD of all of them. With
  // the tile's fits I ~ f(u', v'), D ~ f*(u', v') and spreads sigma, sigma*,
  // (n - n*) sigma* = (sigma* / sigma) (I - f) - (D - f*), linear in u along
  // a row: two multiplies and three adds per pixel.
  std::size_t capacity = 0;
  for (int t : tile_index_) {
    const kernels::Tile& tile = tiles_[static_cast<std::size_t>(t)];
    capacity += static_cast<std::size_t>(tile.u_end - tile.u_begin) * static_cast<std::size_t>(tile.v_end - tile.v_begin);
  }
  residual_.resize(capacity);
  residual_pixel_.resize(capacity);
  std::size_t count = 0;
  const int lo = options_.valid_low, hi = options_.valid_high;
  for (std::size_t a = 0; a < tile_index_.size(); ++a) {
    const kernels::Tile& tile = tiles_[static_cast<std::size_t>(tile_index_[a])];
    const TileFit& fit = tile_fit_[a];
    const double ratio = fit.sigma_desired / fit.sigma;
    // f(u', v') = c0 + c1 u' + c2 v', u' = (u - centre) / length (kernels::tileU).
    const double length = tile.u_end - tile.u_begin, centre = 0.5 * (tile.u_begin + tile.u_end - 1);
    const double slope = (fit.desired(1) - ratio * fit.current(1)) / length;
    for (int v = tile.v_begin; v < tile.v_end; ++v) {
      const double pv = kernels::tileV(tile, v);
      const double at_centre =
          fit.desired(0) + fit.desired(2) * pv - ratio * (fit.current(0) + fit.current(2) * pv);
      const std::uint8_t* current = &im(0, v);
      const std::uint8_t* desired = desired_.data() + static_cast<std::size_t>(v) * width_;
      for (int u = tile.u_begin; u < tile.u_end; ++u) {
        const int i = current[u], d = desired[u];
        if (i < lo || i > hi || d < lo || d > hi) continue;
        residual_[count] = static_cast<float>(ratio * i - d + at_centre + slope * (u - centre));
        residual_pixel_[count] = v * width_ + u;
        ++count;
      }
    }
  }
  residual_.resize(count);
  residual_pixel_.resize(count);
  const detail::MedianAndMad m =
      count ? detail::medianAndMad(residual_, count, scratch_pixels_) : detail::MedianAndMad{};
  const double med = m.median;
  // The scale at least a grey level, as [robust-pixels]'s: at the goal the
  // clean residuals vanish and the rounding to 8 bits is all that is left.
  const double cut = 4.685 * std::max(1.4826 * m.mad, 1.0);
  for (int v = 0; v < height_; ++v) std::copy_n(&im(0, v), width_, masked_.begin() + v * width_);
  // Below valid_low, the second pass leaves the pixel out of every sum of its tile.
  for (std::size_t p = 0; p < count; ++p)
    if (std::abs(residual_[p] - med) > cut) masked_[static_cast<std::size_t>(residual_pixel_[p])] = 0;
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
  auto pass = [&] {
    if (options_.implementation == Implementation::simd)
      kernels::znccPass(in, sums_.data());
    else
      kernels::znccPassScalar(in, sums_.data());
    tileEquations();
  };
  pass();
  if (options_.robust) {
    // The second pass reads the current grey levels with the outlying
    // pixels left out; the gradients stay the image's own.
    maskOutlyingPixels(im);
    in.current = {masked_.data(), width_, height_, width_};
    pass();
  }
  active_ = static_cast<int>(tile_error_.size());
  weight_.assign(tile_error_.size(), 1.0);
  if (options_.robust) {
    // [robust-tiles]: the distance per pixel, sqrt(2 (1 - ZNCC_t)), compares
    // tiles of different valid counts.
    distance_.resize(tile_error_.size());
    for (std::size_t t = 0; t < distance_.size(); ++t)
      distance_[t] = std::sqrt(std::max(0.0, tile_error_[t]) / tile_count_[t]);
    detail::tukeyWeights(distance_, options_.tukey_c, scratch_, weight_);
  }
  NormalEquations ne;
  double error = 0, count = 0;
  for (std::size_t t = 0; t < tile_error_.size(); ++t) {
    ne.H += weight_[t] * tile_H_[t];
    ne.g += weight_[t] * tile_g_[t];
    error += weight_[t] * tile_error_[t];
    count += tile_count_[t];
  }
  ne.sum_squared_error = error;
  ne.count = static_cast<long>(count);
  ne.feature_error = count > 0 ? error / count : 0.0;
  return ne;
}

}  // namespace histvs
