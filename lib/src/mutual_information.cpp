#include "histvs/mutual_information.hpp"

#include <algorithm>
#include <cmath>

#include "histvs/error.hpp"
#include "option_fields.hpp"

namespace histvs {

void MutualInformationOptions::validate() const {
  fields::checkRanges(*this);
  // An enum field holding no declared value fails here, with its sentence.
  (void)toString(jacobian);
  (void)toString(hessian);
  (void)toString(hessian_form);
  (void)toString(window);
  (void)toString(gradient);
  (void)toString(implementation);
}

int MutualInformationOptions::effectiveBorder() const {
  return std::max({border, kernels::gradientRadius(gradient), 1});
}

namespace {

WindowLayout makeLayout(const MutualInformationOptions& o, const CameraParameters& camera, int width, int height) {
  o.validate();
  camera.validate();
  const int b = o.effectiveBorder();
  // At least four pixels per window along each axis.
  if (width - 2 * b < 4 * o.grid_x || height - 2 * b < 4 * o.grid_y)
    detail::fail("A ", width, " x ", height, " image with a border of ", b, " pixels has no room for a ", o.grid_x,
                 " x ", o.grid_y, " grid of MI windows.");
  return WindowLayout(width, height, b, o.grid_x, o.grid_y, o.window, 0.5);
}

void checkImage(const GreyView& im, int w, int h, const char* what) {
  if (im.empty()) detail::fail("The ", what, " image is empty.");
  if (im.width != w || im.height != h)
    detail::fail("The ", what, " image is ", im.width, " x ", im.height, " but the MI feature was built for ", w, " x ",
                 h, ".");
  if (im.stride < im.width) detail::fail("The ", what, " image's stride ", im.stride, " is smaller than its width.");
}

}  // namespace

MutualInformation::MutualInformation(const MutualInformationOptions& options, const CameraParameters& camera,
                                     int width, int height)
    : options_(options), camera_(camera), width_(width), height_(height),
      layout_(makeLayout(options, camera, width, height)) {
  const int nb = kernels::miBinCount(options_.bins);
  const auto n = static_cast<std::size_t>(layout_.count());
  table_.assign(kernels::jointTableStride(options_.bins) * n, 0.0);
  spline_table_.assign(table_.size(), 0.0);
  weights_.assign(static_cast<std::size_t>(nb) * nb * n, 0.0);
  curvature_.assign(kernels::kCurvatureColumns * n, 0.0);
}

kernels::JointHistogramInput MutualInformation::input(const GreyView& current, const PreparedDepthView& depth,
                                                      double z) const {
  if (!hasDesired()) detail::fail("The MI feature has no desired image: call setDesired first.");
  checkImage(current, width_, height_, "current");
  if (!(std::isfinite(z) && z > 0)) detail::fail("Depth Z must be finite and positive, got ", z, ".");
  kernels::JointHistogramInput in;
  in.current = toKernel(current);
  in.desired = {desired_.data(), width_, height_, width_};
  in.camera = camera_.intrinsics();
  in.gradient = options_.gradient;
  in.form = options_.jacobian;
  in.bins = options_.bins;
  in.order = options_.spline_order;
  in.windows = layout_.windows().data();
  in.window_count = layout_.count();
  in.depth.constant_z = z;
  if (!depth.empty()) {
    if (depth.width() != width_ || depth.height() != height_)
      detail::fail("The depth map is ", depth.width(), " x ", depth.height(), " but the image is ", width_, " x ",
                   height_, ".");
    in.depth = {depth.view().data, depth.view().stride, z};
  }
  return in;
}

void MutualInformation::pass(const kernels::JointHistogramInput& in, double* table) const {
  if (options_.implementation == Implementation::simd)
    kernels::jointHistogramPass(in, table);
  else
    kernels::jointHistogramPassScalar(in, table);
}

void MutualInformation::setDesired(const GreyView& desired, const PreparedDepthView& depth, double z) {
  checkImage(desired, width_, height_, "desired");
  desired_.resize(static_cast<std::size_t>(width_) * height_);
  for (int v = 0; v < height_; ++v)
    for (int u = 0; u < width_; ++u) desired_[static_cast<std::size_t>(v) * width_ + u] = desired(u, v);
  const GreyView own(desired_.data(), width_, height_);
  const PreparedDepthView own_depth = depth.copyTo(desired_depth_);
  kernels::JointHistogramInput in = input(own, own_depth, z);
  in.form = kernels::JacobianForm::spline;
  MiDerivatives at_goal;
  reduce(in, options_.hessian == MiHessian::desired, at_goal);
  desired_mi_ = at_goal.mi;
  desired_hessian_ = at_goal.hessian;
}

const MiDerivatives& MutualInformation::evaluate(const GreyView& current, const PreparedDepthView& depth, double z) {
  const kernels::JointHistogramInput in = input(current, depth, z);
  const bool at_current = options_.hessian == MiHessian::current;
  reduce(in, at_current, result_);
  if (!at_current) result_.hessian = desired_hessian_;
  return result_;
}

const MiDerivatives& MutualInformation::evaluate(const double* intensities, const GreyView& gradient_image,
                                                 double z) {
  if (!intensities) detail::fail("The MI feature got no intensities.");
  kernels::JointHistogramInput in = input(gradient_image, {}, z);
  in.current = {nullptr, width_, height_, width_};
  in.float_current = intensities;
  in.gradient_image = gradient_image.data;
  in.gradient_stride = gradient_image.stride;
  reduce(in, true, result_);
  return result_;
}

// docs/derivation.md [mi], [mi-gradient], [mi-hessian], per window and summed
// ([mi-windows]). Empty bins (p_ij = 0) add nothing: 0 log 0 = 0, and a bin
// no pixel reaches has dp_ij = 0 too, the splines being C^1.
void MutualInformation::reduce(kernels::JointHistogramInput in, bool with_hessian, MiDerivatives& out) {
  const int nb = kernels::miBinCount(options_.bins);
  const std::size_t bb = static_cast<std::size_t>(nb) * nb, stride = kernels::jointTableStride(options_.bins);
  pass(in, table_.data());
  const double* spline = table_.data();
  if (with_hessian && in.form == kernels::JacobianForm::kernel) {
    in.form = kernels::JacobianForm::spline;
    pass(in, spline_table_.data());
    spline = spline_table_.data();
  }
  out = MiDerivatives{};
  double pi[kernels::miBinCount(64)], pj[kernels::miBinCount(64)];
  for (int k = 0; k < layout_.count(); ++k) {
    const double* P = table_.data() + stride * k;
    const double* D = P + bb;
    const double* Ds = spline + stride * k + bb;
    double* t = weights_.data() + bb * k;
    double total = 0;
    for (std::size_t i = 0; i < bb; ++i) total += P[i];
    if (!(total > 0)) detail::fail("MI window ", k, " holds no pixel weight.");
    const double inv = 1.0 / total;
    std::fill(pi, pi + nb, 0.0);
    std::fill(pj, pj + nb, 0.0);
    for (int a = 0; a < nb; ++a)
      for (int b = 0; b < nb; ++b) {
        pi[a] += P[a * nb + b] * inv;
        pj[b] += P[a * nb + b] * inv;
      }
    for (int a = 0; a < nb; ++a)
      for (int b = 0; b < nb; ++b) {
        const std::size_t i = static_cast<std::size_t>(a) * nb + b;
        const double p = P[i] * inv;
        t[i] = 0;
        if (!(p > 0)) continue;
        out.mi += p * std::log(p / (pi[a] * pj[b]));
        t[i] = 1 + std::log(p / pi[a]);
        out.gradient += Eigen::Map<const Vector6d>(D + 6 * i) * (inv * t[i]);
      }
    if (!with_hessian) continue;
    Matrix6d first = Matrix6d::Zero();
    for (int a = 0; a < nb; ++a) {
      if (!(pi[a] > 0)) continue;
      Vector6d da = Vector6d::Zero();
      for (int b = 0; b < nb; ++b) {
        const std::size_t i = static_cast<std::size_t>(a) * nb + b;
        const double p = P[i] * inv;
        if (!(p > 0)) continue;
        const Vector6d d = Eigen::Map<const Vector6d>(Ds + 6 * i) * inv;
        const double c = options_.hessian_form == MiHessianForm::paper ? 1 / p - 1 / pi[a] : 1 / p;
        first.noalias() += c * d * d.transpose();
        da += d;
      }
      if (options_.hessian_form == MiHessianForm::exact) first.noalias() -= da * da.transpose() / pi[a];
    }
    out.hessian += first;
  }
  if (!with_hessian) return;
  in.form = kernels::JacobianForm::spline;
  if (options_.implementation == Implementation::simd)
    kernels::jointCurvaturePass(in, weights_.data(), curvature_.data());
  else
    kernels::jointCurvaturePassScalar(in, weights_.data(), curvature_.data());
  for (int k = 0; k < layout_.count(); ++k) {
    const double* P = table_.data() + stride * k;
    double total = 0;
    for (std::size_t i = 0; i < bb; ++i) total += P[i];
    const double* S = curvature_.data() + kernels::kCurvatureColumns * k;
    int n = 0;
    for (int r = 0; r < 6; ++r)
      for (int q = r; q < 6; ++q, ++n) {
        out.hessian(r, q) += S[n] / total;
        if (q != r) out.hessian(q, r) += S[n] / total;
      }
  }
}

}  // namespace histvs
