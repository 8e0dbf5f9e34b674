#include "histvs/prefiltered_servo_feature.hpp"

#include <cmath>

#include "histvs/error.hpp"
#include "histvs_kernels/gaussian_blur.hpp"

namespace histvs {

PrefilteredServoFeature::PrefilteredServoFeature(std::unique_ptr<ServoFeature> inner, double sigma, int width,
                                                 int height)
    : inner_(std::move(inner)), sigma_(sigma), width_(width), height_(height) {
  if (!inner_) detail::fail("A prefiltered feature needs a feature to filter for, got none.");
  if (!(std::isfinite(sigma) && sigma > 0 && sigma <= 20))
    detail::fail("The pre-filter's sigma must be in (0, 20] pixels, got ", sigma, ".");
  if (width < 1 || height < 1) detail::fail("Image size must be positive, got ", width, " x ", height, ".");
  taps_ = kernels::gaussianTaps(sigma);
  const auto n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  scratch_.resize(n);
  desired_.resize(n);
  current_.resize(n);
}

Frame PrefilteredServoFeature::filtered(const Frame& frame, std::vector<std::uint8_t>& buffer) {
  const GreyView& in = frame.image;
  if (in.empty() || in.width != width_ || in.height != height_)
    detail::fail("The prefiltered feature expects ", width_, " x ", height_, " images, got ", in.width, " x ",
                 in.height, ".");
  kernels::gaussianBlur(toKernel(in), taps_, scratch_.data(), buffer.data(), width_);
  Frame out = frame;
  out.image = GreyView(buffer.data(), width_, height_);
  return out;
}

void PrefilteredServoFeature::setDesired(const Frame& desired) { inner_->setDesired(filtered(desired, desired_)); }

NormalEquations PrefilteredServoFeature::evaluate(const Frame& current, int iteration) {
  return inner_->evaluate(filtered(current, current_), iteration);
}

std::string PrefilteredServoFeature::name() const { return "prefiltered " + inner_->name(); }

nlohmann::json PrefilteredServoFeature::describe() const {
  return {{"type", "prefiltered"}, {"sigma_px", sigma_}, {"feature", inner_->describe()}};
}

}  // namespace histvs
