#include "histvs/orientation_servo_feature.hpp"

#include <algorithm>
#include <cmath>

#include "histvs/error.hpp"
#include "robust_windows.hpp"
#include "option_fields.hpp"

namespace histvs {

void OrientationServoOptions::validate() const {
  fields::checkRanges(*this);
  if (jacobian == JacobianForm::kernel && window != WindowShape::cos2)
    detail::fail(
        "The kernel form of the orientation Jacobian needs windows that vanish on their border (cos2); "
        "got ",
        toString(window), " windows.");
}

int OrientationServoOptions::effectiveBorder() const { return std::max(border, kernels::gradientRadius(gradient) + 1); }

namespace {

WindowLayout orientationLayout(const OrientationServoOptions& o, const CameraParameters& camera, int width,
                               int height) {
  o.validate();
  camera.validate();
  const int b = o.effectiveBorder();
  if (width - 2 * b < 8 * o.grid_x || height - 2 * b < 8 * o.grid_y)
    detail::fail("A ", width, " x ", height, " image with a border of ", b, " pixels has no room for a ", o.grid_x,
                 " x ", o.grid_y, " grid of orientation windows.");
  return WindowLayout(width, height, b, o.grid_x, o.grid_y, o.window, 0.5);
}

}  // namespace

OrientationServoFeature::OrientationServoFeature(const OrientationServoOptions& options, const CameraParameters& camera,
                                                 int width, int height)
    : options_(options),
      camera_(camera),
      width_(width),
      height_(height),
      layout_(orientationLayout(options, camera, width, height)),
      depth_(options.depth, widenedToReach(options.depth_edges, kernels::gradientRadius(options.gradient) + 1)),
      distance_(static_cast<std::size_t>(layout_.count())),
      scratch_(distance_.size()),
      weight_(distance_.size()) {
  table_.assign(static_cast<std::size_t>(layout_.count()) * options_.bins * kernels::kOrientationColumns, 0.0);
  kernels::OrientationPassInput probe;
  probe.image.width = width;
  probe.windows = layout_.windows().data();
  probe.window_count = layout_.count();
  probe.bins = options_.bins;
  scratch_floats_.assign(kernels::orientationScratchFloats(probe), 0.0f);
  for (Histograms* h : {&current_, &desired_}) {
    h->h.setZero(layout_.count(), options_.bins);
    h->dh.setZero(static_cast<Eigen::Index>(layout_.count()) * options_.bins, 6);
  }
}

// docs/derivation.md [orientation-histogram], [orientation-jacobian]: the
// table's moments into h and dh, bins taken around the circle. A window
// without any gradient (a uniform patch, or the view off the scene) has
// the empty histogram and no Jacobian ([orientation-empty-window]).
void OrientationServoFeature::run(const kernels::OrientationPassInput& in, Histograms& out) {
  if (options_.implementation == Implementation::simd)
    kernels::orientationPass(in, table_.data(), scratch_floats_.data());
  else
    kernels::orientationPassScalar(in, table_.data());
  const int bins = options_.bins, cols = kernels::kOrientationColumns;
  const double a = bins / (2 * M_PI);
  out.h.resize(layout_.count(), bins);
  out.dh.resize(static_cast<Eigen::Index>(layout_.count()) * bins, 6);
  int windows_seen = 0;
  for (int k = 0; k < layout_.count(); ++k) {
    const double* t = table_.data() + static_cast<std::size_t>(k) * bins * cols;
    double mass = 0;
    Vector6d dmass = Vector6d::Zero();
    for (int j = 0; j < bins; ++j) {
      const double* row = t + j * cols;
      const double* prev = t + ((j + bins - 1) % bins) * cols;
      out.h(k, j) = row[0] - row[1] + prev[1];
      mass += row[0];
      for (int c = 0; c < 6; ++c) {
        const double d = row[2 + c] - row[8 + c] + prev[8 + c] + a * (row[14 + c] - prev[14 + c]);
        out.dh(static_cast<Eigen::Index>(k) * bins + j, c) = d;
        dmass(c) += d;
      }
    }
    if (!(mass > 0)) {
      out.h.row(k).setZero();
      out.dh.middleRows(static_cast<Eigen::Index>(k) * bins, bins).setZero();
      continue;
    }
    ++windows_seen;
    for (int j = 0; j < bins; ++j) {
      const Eigen::Index r = static_cast<Eigen::Index>(k) * bins + j;
      out.h(k, j) /= mass;
      out.dh.row(r) = (out.dh.row(r) - out.h(k, j) * dmass.transpose()) / mass;
    }
  }
  if (windows_seen == 0)
    throw UndefinedFeature("The image has no gradient in any orientation window (uniform in all " +
                           std::to_string(layout_.count()) + "): its orientation histograms are undefined.");
}

void OrientationServoFeature::compute(const GreyView& image, const PreparedDepthView& depth, double z, Histograms& out) {
  if (image.empty() || image.width != width_ || image.height != height_)
    detail::fail("The orientation feature expects ", width_, " x ", height_, " images, got ", image.width, " x ",
                 image.height, ".");
  if (!(std::isfinite(z) && z > 0)) detail::fail("Depth Z must be finite and positive, got ", z, ".");
  kernels::OrientationPassInput in;
  in.image = toKernel(image);
  in.depth = {depth.view().data, depth.view().stride, z};
  in.camera = camera_.intrinsics();
  in.gradient = options_.gradient;
  in.form = options_.jacobian;
  in.bins = options_.bins;
  in.windows = layout_.windows().data();
  in.window_count = layout_.count();
  run(in, out);
}

void OrientationServoFeature::compute(const double* intensities, std::ptrdiff_t stride, double z, Histograms& out) {
  kernels::OrientationPassInput in;
  in.image = {nullptr, width_, height_, stride};
  in.float_image = intensities;
  in.depth = {nullptr, 0, z};
  in.camera = camera_.intrinsics();
  in.gradient = options_.gradient;
  in.form = options_.jacobian;
  in.bins = options_.bins;
  in.windows = layout_.windows().data();
  in.window_count = layout_.count();
  run(in, out);
}

void OrientationServoFeature::setDesired(const Frame& desired) {
  depth_.setDesired(desired);
  compute(desired.image, depth_.desired(), desired.constant_z, desired_);
  has_desired_ = true;
}

NormalEquations OrientationServoFeature::evaluate(const Frame& frame) {
  if (!has_desired_) detail::fail("The orientation feature has no desired image: call setDesired first.");
  compute(frame.image, depth_.select(frame), frame.constant_z, current_);
  const Histograms& jac = options_.interaction_at_desired ? desired_ : current_;
  binResiduals(current_.h, desired_.h, options_.sqrt_epsilon, e_, &jac.dh, &jac.h, &J_);
  const double error = e_.squaredNorm();
  if (options_.robust) detail::weighWindows(e_, J_, options_.bins, options_.tukey_c, distance_, scratch_, weight_);
  NormalEquations ne;
  ne.H.noalias() = J_.transpose() * J_;
  ne.g.noalias() = J_.transpose() * e_;
  ne.sum_squared_error = e_.squaredNorm();
  ne.count = e_.size();
  ne.feature_error = error;
  return ne;
}

}  // namespace histvs
