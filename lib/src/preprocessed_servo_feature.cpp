#include "histvs/preprocessed_servo_feature.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "histvs/error.hpp"
#include "histvs_kernels/gaussian_blur.hpp"

namespace histvs {

namespace {

// The grey level below which `fraction` of the pixels lie.
int percentile(const std::array<long, 256>& histogram, long count, double fraction) {
  const double target = fraction * static_cast<double>(count);
  long below = 0;
  for (int g = 0; g < 256; ++g) {
    below += histogram[static_cast<std::size_t>(g)];
    if (static_cast<double>(below) >= target) return g;
  }
  return 255;
}

// Remaps `image` (w x h, contiguous) in place so that its 5th and 95th
// percentiles land on 32 and 224.
void normalize(std::uint8_t* image, int w, int h) {
  std::array<long, 256> histogram{};
  const long n = static_cast<long>(w) * h;
  for (long i = 0; i < n; ++i) ++histogram[image[i]];
  const int lo = percentile(histogram, n, 0.05), hi = percentile(histogram, n, 0.95);
  if (hi <= lo) return;  // a flat image has no contrast to normalise
  const double gain = (224.0 - 32.0) / (hi - lo);
  std::array<std::uint8_t, 256> table{};
  for (int g = 0; g < 256; ++g)
    table[static_cast<std::size_t>(g)] =
        static_cast<std::uint8_t>(std::clamp(std::lround(32.0 + gain * (g - lo)), 0L, 255L));
  for (long i = 0; i < n; ++i) image[i] = table[image[i]];
}

}  // namespace

void Preprocessing::validate() const {
  if (!(std::isfinite(blur_sigma) && blur_sigma >= 0 && blur_sigma <= 20))
    detail::fail("The pre-filter's sigma must be in [0, 20] pixels, got ", blur_sigma, ".");
}

PreprocessedServoFeature::PreprocessedServoFeature(std::unique_ptr<ServoFeature> inner,
                                                   const Preprocessing& preprocessing, int width, int height)
    : inner_(std::move(inner)), pre_(preprocessing), width_(width), height_(height) {
  if (!inner_) detail::fail("A preprocessed feature needs a feature to preprocess for, got none.");
  pre_.validate();
  if (width < 1 || height < 1) detail::fail("Image size must be positive, got ", width, " x ", height, ".");
  if (pre_.blur_sigma > 0) taps_ = kernels::gaussianTaps(pre_.blur_sigma);
  const auto n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  scratch_.resize(n);
  desired_.resize(n);
  current_.resize(n);
}

Frame PreprocessedServoFeature::preprocessed(const Frame& frame, std::vector<std::uint8_t>& buffer) {
  const GreyView& in = frame.image;
  if (in.empty() || in.width != width_ || in.height != height_)
    detail::fail("The preprocessed feature expects ", width_, " x ", height_, " images, got ", in.width, " x ",
                 in.height, ".");
  if (pre_.blur_sigma > 0) {
    kernels::gaussianBlur(toKernel(in), taps_, scratch_.data(), buffer.data(), width_);
  } else {
    for (int v = 0; v < height_; ++v)
      std::copy(in.data + static_cast<std::ptrdiff_t>(v) * in.stride,
                in.data + static_cast<std::ptrdiff_t>(v) * in.stride + width_,
                buffer.data() + static_cast<std::ptrdiff_t>(v) * width_);
  }
  if (pre_.normalize) normalize(buffer.data(), width_, height_);
  Frame out = frame;
  out.image = GreyView(buffer.data(), width_, height_);
  return out;
}

void PreprocessedServoFeature::setDesired(const Frame& desired) {
  inner_->setDesired(preprocessed(desired, desired_));
}

NormalEquations PreprocessedServoFeature::evaluate(const Frame& current) {
  return inner_->evaluate(preprocessed(current, current_));
}

std::string PreprocessedServoFeature::name() const {
  std::string n = inner_->name();
  if (pre_.normalize) n = "normalised " + n;
  if (pre_.blur_sigma > 0) n = "blurred " + n;
  return n;
}

}  // namespace histvs
