#include "histvs/colour_servo_feature.hpp"

#include "histvs/error.hpp"
#include "option_fields.hpp"
#include "robust_windows.hpp"

namespace histvs {

void ColourServoOptions::validate() const {
  if (space != ColourSpace::rgb && space != ColourSpace::rg_chromaticity && space != ColourSpace::hue_saturation)
    detail::fail("Colour space must be rgb, rg-chromaticity or hue-saturation, got value ", static_cast<int>(space),
                 ".");
  HistogramGridOptions::validate();
  fields::checkRanges(*this);
}

ColourServoFeature::ColourServoFeature(const ColourServoOptions& options, const CameraParameters& camera, int width,
                                       int height)
    : options_((options.validate(), options)), width_(width), height_(height), depth_(options.depth, options.depth_edges) {
  for (int q = 0; q < options_.planes(); ++q) {
    current_.emplace_back(options_, camera, width, height);
    desired_.emplace_back(options_, camera, width, height);
  }
  if (options_.space != ColourSpace::rgb)
    for (auto& c : chroma_) c.assign(static_cast<std::size_t>(width) * height, 0);
  distance_.assign(static_cast<std::size_t>(current_[0].windowCount()) * options_.planes(), 0.0);
  scratch_ = weight_ = distance_;
}

GreyView ColourServoFeature::plane(int q) const {
  if (q < 0 || q >= options_.planes())
    detail::fail("Colour plane ", q, " does not exist; the ", toString(options_.space), " space has planes 0..",
                 options_.planes() - 1, ".");
  return planes_[static_cast<std::size_t>(q)];
}

void ColourServoFeature::computeGrids(const Frame& frame, const PreparedDepthView& depth, std::vector<HistogramGrid>& grids) {
  if (!frame.hasColour())
    detail::fail("The colour feature needs the frame's colour planes (Frame::colour); the frame is grey.");
  for (const GreyView& c : frame.colour)
    if (c.width != width_ || c.height != height_ || c.stride != frame.colour[0].stride)
      detail::fail("The colour planes must all be ", width_, " x ", height_,
                   " with one stride; got a plane of ", c.width, " x ", c.height, " with stride ", c.stride, ".");
  if (options_.space == ColourSpace::rgb) {
    planes_ = frame.colour;
  } else {
    const kernels::ColourImage in{frame.colour[0].data, frame.colour[1].data, frame.colour[2].data,
                                  width_,               height_,             frame.colour[0].stride};
    const auto space =
        options_.space == ColourSpace::rg_chromaticity ? kernels::ChromaticitySpace::rg : kernels::ChromaticitySpace::hs;
    if (options_.implementation == Implementation::simd)
      kernels::chromaticity(in, space, chroma_[0].data(), chroma_[1].data(), width_);
    else
      kernels::chromaticityScalar(in, space, chroma_[0].data(), chroma_[1].data(), width_);
    planes_ = {GreyView(chroma_[0].data(), width_, height_), GreyView(chroma_[1].data(), width_, height_), GreyView()};
  }
  for (int q = 0; q < options_.planes(); ++q) {
    HistogramGrid& g = grids[static_cast<std::size_t>(q)];
    if (depth.empty())
      g.compute(planes_[static_cast<std::size_t>(q)], frame.constant_z);
    else
      g.compute(planes_[static_cast<std::size_t>(q)], depth);
  }
}

void ColourServoFeature::stack(const std::vector<HistogramGrid>& grids, Histograms& out) {
  const Eigen::Index windows = grids[0].windowCount(), bins = grids[0].bins();
  const auto planes = static_cast<Eigen::Index>(grids.size());
  out.h.resize(planes * windows, bins);
  out.dh.resize(planes * windows * bins, 6);
  for (Eigen::Index q = 0; q < planes; ++q) {
    out.h.middleRows(q * windows, windows) = grids[static_cast<std::size_t>(q)].histograms();
    out.dh.middleRows(q * windows * bins, windows * bins) = grids[static_cast<std::size_t>(q)].histogramJacobian();
  }
}

void ColourServoFeature::compute(const Frame& frame, const PreparedDepthView& depth, Histograms& out) {
  computeGrids(frame, depth, current_);
  stack(current_, out);
}

void ColourServoFeature::setDesired(const Frame& desired) {
  depth_.setDesired(desired);
  computeGrids(desired, depth_.desired(), desired_);
  stack(desired_, des_);
  has_desired_ = true;
}

NormalEquations ColourServoFeature::evaluate(const Frame& frame) {
  if (!has_desired_) detail::fail("The colour feature has no desired image: call setDesired first.");
  compute(frame, depth_.select(frame), cur_);
  const Histograms& jac = options_.interaction_at_desired ? des_ : cur_;
  binResiduals(cur_.h, des_.h, options_.sqrt_epsilon, e_, &jac.dh, &jac.h, &J_);
  // The loop records the unweighted error: sum of rho over every plane's windows.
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
