#include "histvs/photometric.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include "histvs/error.hpp"
#include "histvs/parallel.hpp"
#include "histvs_kernels/simd.hpp"
#include "option_fields.hpp"

namespace histvs {

void PhotometricOptions::validate() const {
  fields::checkRanges(*this);
  if (border < kernels::gradientRadius(gradient))
    detail::fail("Photometric border must be at least the gradient filter's reach (", kernels::gradientRadius(gradient),
                 " pixels), got ", border, ".");
}

Photometric::Photometric(const PhotometricOptions& options, const CameraParameters& camera, int width, int height)
    : options_(options), camera_(camera), width_(width), height_(height) {
  options_.validate();
  camera_.validate();
  if (width <= 2 * options_.border || height <= 2 * options_.border)
    detail::fail("A ", width, " x ", height, " image has no pixel inside a border of ", options_.border, " pixels.");
}

namespace {

void checkSize(const GreyView& im, int w, int h, const char* what) {
  if (im.empty()) detail::fail("The ", what, " image is empty.");
  if (im.width != w || im.height != h)
    detail::fail("The ", what, " image is ", im.width, " x ", im.height, " but the feature was built for ", w, " x ", h,
                 ".");
}

}  // namespace

void Photometric::setDesired(const GreyView& desired) {
  checkSize(desired, width_, height_, "desired");
  desired_.resize(static_cast<std::size_t>(width_) * height_);
  for (int v = 0; v < height_; ++v)
    for (int u = 0; u < width_; ++u) desired_[static_cast<std::size_t>(v) * width_ + u] = desired(u, v);
}

kernels::PhotometricPassInput Photometric::input(const GreyView& current) const {
  if (!hasDesired()) detail::fail("The photometric feature has no desired image: call setDesired first.");
  checkSize(current, width_, height_, "current");
  kernels::PhotometricPassInput in;
  in.current = toKernel(current);
  in.desired = {desired_.data(), width_, height_, width_};
  in.camera = camera_.intrinsics();
  in.gradient = options_.gradient;
  in.gradient_from_desired = options_.interaction_at_desired;
  in.border = options_.border;
  return in;
}

namespace {

// Strip s of `strips`: a band of columns, as a pass input of its own. The
// views start `border` columns left of the strip so that the kernel's border
// columns are the neighbours the gradient needs, and u0 moves with the
// origin. Columns rather than rows: the vectorised pass walks each column of
// 16 pixels down the rows (docs/derivation.md [photometric-moments]), and a
// short walk pays its start-up again and again (eight row strips took
// 36.5 us a frame, eight column strips 28.6 and one strip 26.3, at
// 320 x 240 on one thread). Strips start at multiples of kStripAlignment
// columns, so that the kernel's columns fill up inside each strip.
constexpr int kStrips = 8;
constexpr int kStripAlignment = 16;

kernels::PhotometricPassInput strip(const kernels::PhotometricPassInput& in, int s, int strips = kStrips) {
  const int blocks = (in.current.width - 2 * in.border) / kStripAlignment;
  const int a = in.border + blocks * s / strips * kStripAlignment;
  const int b = s + 1 == strips ? in.current.width - in.border
                                : in.border + blocks * (s + 1) / strips * kStripAlignment;
  const int left = a - in.border;
  kernels::PhotometricPassInput p = in;
  p.current.data += left;
  p.desired.data += left;
  p.current.width = p.desired.width = b - a + 2 * in.border;
  if (p.depth.data) p.depth.data += left;
  p.camera.u0 -= left;
  return p;
}

// The strips' sums, added in strip order whatever the thread count.
NormalEquations total(const std::array<kernels::PhotometricNormalEquations, kStrips>& parts) {
  NormalEquations ne;
  for (const auto& out : parts) {
    ne.H += Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(out.H);
    ne.g += Eigen::Map<const Vector6d>(out.g);
    ne.sum_squared_error += out.sum_squared_error;
    ne.count += out.pixel_count;
  }
  ne.feature_error = ne.count ? ne.sum_squared_error / static_cast<double>(ne.count) : 0.0;
  return ne;
}

NormalEquations run(const kernels::PhotometricPassInput& in, Implementation impl, int threads) {
  std::array<kernels::PhotometricNormalEquations, kStrips> parts;
  parallelFor(threads, kStrips, [&](int s) {
    const kernels::PhotometricPassInput p = strip(in, s);
    if (impl == Implementation::simd)
      kernels::photometricPass(p, &parts[s], nullptr);
    else
      kernels::photometricPassScalar(p, &parts[s]);
  });
  return total(parts);
}

// The guessed scale, when the image's errors have exactly its median and MAD
// (histvs_kernels/photometric_pass.hpp). A guess no image could have is not
// counted.
std::optional<kernels::TukeyScale> heldScale(const kernels::PhotometricPassInput& in, const kernels::TukeyScale& guess,
                                             Implementation impl) {
  const double m = guess.median, a = guess.mad;
  if (!(std::isfinite(m) && std::isfinite(a) && m == std::floor(m) && a == std::floor(a) && std::abs(m) <= 255 &&
        a >= 0 && a <= 510))
    return std::nullopt;
  const int median = static_cast<int>(m), mad = static_cast<int>(a);
  kernels::TukeyScaleCounts counts;
  if (impl == Implementation::simd)
    kernels::photometricScaleCounts(in, median, mad, &counts);
  else
    kernels::photometricScaleCountsScalar(in, median, mad, &counts);
  if (!kernels::scaleHolds(counts)) return std::nullopt;
  return kernels::tukeyScale(median, mad);
}

// The error histogram's counts add exactly, so it takes one strip per
// thread (each call pays for clearing and adding its interleaved copies);
// its median and MAD weigh every strip's pixels alike.
kernels::TukeyScale histogramScale(const kernels::PhotometricPassInput& in, Implementation impl, int threads) {
  std::array<kernels::PhotometricErrorHistogram, kStrips> histograms;
  const int histogram_strips = std::min(threads, kStrips);
  parallelFor(threads, histogram_strips, [&](int s) {
    const kernels::PhotometricPassInput p = strip(in, s, histogram_strips);
    if (impl == Implementation::simd)
      kernels::photometricErrorHistogram(p, &histograms[s]);
    else
      kernels::photometricErrorHistogramScalar(p, &histograms[s]);
  });
  kernels::PhotometricErrorHistogram image;
  for (int s = 0; s < histogram_strips; ++s) kernels::addErrorHistogram(histograms[s], &image);
  return kernels::tukeyScale(image);
}

NormalEquations runRobust(const kernels::PhotometricPassInput& in, Implementation impl, int threads,
                          RobustScaleCarry* carry) {
  std::optional<kernels::TukeyScale> held;
  // The check runs on the calling thread: it takes a few microseconds, and
  // handing half of it to a second thread cost more than it saved (the
  // paper-occlusion frames on two threads: 57.8 against 47.0 us a frame).
  if (carry && carry->scale) held = heldScale(in, *carry->scale, impl);
  const kernels::TukeyScale scale = held ? *held : histogramScale(in, impl, threads);
  if (carry) {
    carry->scale = scale;
    ++carry->frames;
    carry->held += held.has_value();
  }
  std::array<kernels::PhotometricNormalEquations, kStrips> parts;
  parallelFor(threads, kStrips, [&](int s) {
    const kernels::PhotometricPassInput p = strip(in, s);
    if (impl == Implementation::simd)
      kernels::robustPhotometricPass(p, scale, &parts[s], nullptr);
    else
      kernels::robustPhotometricPassScalar(p, scale, &parts[s]);
  });
  return total(parts);
}

}  // namespace

NormalEquations Photometric::normalEquations(const GreyView& current, double z) const {
  if (!(std::isfinite(z) && z > 0)) detail::fail("Depth Z must be finite and positive, got ", z, ".");
  kernels::PhotometricPassInput in = input(current);
  in.depth.constant_z = z;
  return run(in, options_.implementation, options_.threads);
}

kernels::PhotometricPassInput Photometric::input(const GreyView& current, const PreparedDepthView& depth) const {
  kernels::PhotometricPassInput in = input(current);
  if (depth.empty() || depth.width() != width_ || depth.height() != height_)
    detail::fail("The depth map is ", depth.width(), " x ", depth.height(), " but the image is ", width_, " x ",
                 height_, ".");
  in.depth = {depth.view().data, depth.view().stride, 0.0};
  return in;
}

PreparedDepthView Photometric::prepare(const DepthView& raw_depth, std::vector<float>& buffer) const {
  const DepthEdgeOptions edges = widenedToReach(DepthEdgeOptions{}, kernels::gradientRadius(options_.gradient));
  std::vector<float> scratch;
  return prepareDepthMap(raw_depth, edges, edges.edge_radius, buffer, scratch);
}

NormalEquations Photometric::normalEquations(const GreyView& current, const PreparedDepthView& depth) const {
  return run(input(current, depth), options_.implementation, options_.threads);
}

NormalEquations Photometric::normalEquations(const GreyView& current, const DepthView& raw_depth) const {
  std::vector<float> buffer;
  return normalEquations(current, prepare(raw_depth, buffer));
}

NormalEquations Photometric::robustNormalEquations(const GreyView& current, double z, RobustScaleCarry* carry) const {
  if (!(std::isfinite(z) && z > 0)) detail::fail("Depth Z must be finite and positive, got ", z, ".");
  kernels::PhotometricPassInput in = input(current);
  in.depth.constant_z = z;
  return runRobust(in, options_.implementation, options_.threads, carry);
}

NormalEquations Photometric::robustNormalEquations(const GreyView& current, const PreparedDepthView& depth,
                                                   RobustScaleCarry* carry) const {
  return runRobust(input(current, depth), options_.implementation, options_.threads, carry);
}

NormalEquations Photometric::robustNormalEquations(const GreyView& current, const DepthView& raw_depth,
                                                   RobustScaleCarry* carry) const {
  std::vector<float> buffer;
  return robustNormalEquations(current, prepare(raw_depth, buffer), carry);
}

void Photometric::interaction(const GreyView& current, double z,
                              Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>& L, Eigen::VectorXd& e) const {
  if (!(std::isfinite(z) && z > 0)) detail::fail("Depth Z must be finite and positive, got ", z, ".");
  kernels::PhotometricPassInput in = input(current);
  in.depth.constant_z = z;
  const auto n = static_cast<Eigen::Index>(kernels::photometricPixelCount(in));
  L.resize(n, 6);
  e.resize(n);
  kernels::photometricInteractionScalar(in, L.data(), e.data());
}

void Photometric::interaction(const GreyView& current, const PreparedDepthView& depth,
                              Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>& L, Eigen::VectorXd& e) const {
  const kernels::PhotometricPassInput in = input(current, depth);
  const auto n = static_cast<Eigen::Index>(kernels::photometricPixelCount(in));
  L.resize(n, 6);
  e.resize(n);
  kernels::photometricInteractionScalar(in, L.data(), e.data());
}

void Photometric::interaction(const GreyView& current, const DepthView& raw_depth,
                              Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>& L, Eigen::VectorXd& e) const {
  std::vector<float> buffer;
  interaction(current, prepare(raw_depth, buffer), L, e);
}

}  // namespace histvs
