#include "histvs/preprocessed_servo_feature.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "histvs/error.hpp"
#include "histvs_kernels/gaussian_blur.hpp"
#include "light_tracker.hpp"
#include "option_fields.hpp"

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

// The affine remap that sends the 5th and 95th percentiles of `image` (w x
// h, contiguous) to 32 and 224 [intensity-normalisation]; the identity for
// a flat image, which has no contrast to normalise.
struct Remap {
  double gain = 1, offset = 0;
};

Remap percentileRemap(const std::uint8_t* image, long n) {
  std::array<long, 256> histogram{};
  for (long i = 0; i < n; ++i) ++histogram[image[i]];
  const int lo = percentile(histogram, n, 0.05), hi = percentile(histogram, n, 0.95);
  if (hi <= lo) return {};
  const double gain = (224.0 - 32.0) / (hi - lo);
  return {gain, 32.0 - gain * lo};
}

std::uint8_t grey(double value) { return static_cast<std::uint8_t>(std::clamp(std::lround(value), 0L, 255L)); }

void remap(std::uint8_t* image, long n, Remap r) {
  std::array<std::uint8_t, 256> table{};
  for (int g = 0; g < 256; ++g) table[static_cast<std::size_t>(g)] = grey(r.offset + r.gain * g);
  for (long i = 0; i < n; ++i) image[i] = table[image[i]];
}

void normalize(std::uint8_t* image, int w, int h) {
  const long n = static_cast<long>(w) * h;
  remap(image, n, percentileRemap(image, n));
}

// The frame brought back to the first frame's light by `light`, then
// remapped by `r` [light-tracking]: by a table when the light map is the
// same across the image, per pixel when it has a gradient. `us` holds each
// column's u.
void undoLight(std::uint8_t* image, int w, int h, const std::vector<double>& us, const detail::LightMap& light,
               Remap r) {
  if (light.slope_u == 0 && light.slope_v == 0) {
    remap(image, static_cast<long>(w) * h, {r.gain * light.gain, r.gain * light.offset + r.offset});
    return;
  }
  // The same arithmetic for every pixel as LightMap::at, and the rounding
  // of grey() without a library call, so that the loop vectorises.
  for (int y = 0; y < h; ++y) {
    const double v = (2.0 * y + 1) / h - 1;
    std::uint8_t* row = image + static_cast<std::ptrdiff_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      const double value = r.offset + r.gain * light.at(row[x], us[static_cast<std::size_t>(x)], v);
      row[x] = static_cast<std::uint8_t>(static_cast<int>(std::clamp(value, 0.0, 255.0) + 0.5));
    }
  }
}

}  // namespace

void Preprocessing::validate() const {
  fields::checkRanges(*this);
  if (track_light && !normalize)
    detail::fail("Light tracking undoes a change of light before the intensity normalisation; it needs normalize "
                 "on (track_light true, normalize false).");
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
  if (pre_.track_light) {
    tracker_ = std::make_unique<detail::LightTracker>();
    column_u_.resize(static_cast<std::size_t>(width));
    for (int x = 0; x < width; ++x) column_u_[static_cast<std::size_t>(x)] = (2.0 * x + 1) / width - 1;
  }
}

PreprocessedServoFeature::~PreprocessedServoFeature() = default;

Frame PreprocessedServoFeature::filtered(const Frame& frame, std::vector<std::uint8_t>& buffer) {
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
  Frame out = frame;
  out.image = GreyView(buffer.data(), width_, height_);
  return out;
}

void PreprocessedServoFeature::setDesired(const Frame& desired) {
  const Frame f = filtered(desired, desired_);
  if (pre_.normalize) normalize(desired_.data(), width_, height_);
  if (tracker_) tracker_->reset();
  inner_->setDesired(f);
}

NormalEquations PreprocessedServoFeature::evaluate(const Frame& current) {
  const Frame f = filtered(current, current_);
  if (tracker_) {
    const bool first = !tracker_->started();
    tracker_->observe(current_.data(), width_, height_);
    if (first) {
      const Remap r = percentileRemap(current_.data(), static_cast<long>(width_) * height_);
      reference_gain_ = r.gain;
      reference_offset_ = r.offset;
    }
    undoLight(current_.data(), width_, height_, column_u_, tracker_->map(), {reference_gain_, reference_offset_});
  } else if (pre_.normalize) {
    normalize(current_.data(), width_, height_);
  }
  return inner_->evaluate(f);
}

std::string PreprocessedServoFeature::name() const {
  std::string n = inner_->name();
  if (pre_.normalize) n = "normalised " + n;
  if (pre_.track_light) n = "light-tracked " + n;
  if (pre_.blur_sigma > 0) n = "blurred " + n;
  return n;
}

}  // namespace histvs
