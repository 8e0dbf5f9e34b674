#include "histvs_sim/plant/perturbation.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "histvs/error.hpp"
#include "histvs_sim/render/texture.hpp"

namespace histvs::sim {

namespace {

bool finite(double v) { return std::isfinite(v); }

// A standard normal deviate from two 53-bit uniforms (Box-Muller): the same
// on every platform, unlike std::normal_distribution.
double normal(std::mt19937_64& g) {
  const double u1 = (static_cast<double>(g() >> 11) + 0.5) * 0x1.0p-53;
  const double u2 = static_cast<double>(g() >> 11) * 0x1.0p-53;
  return std::sqrt(-2 * std::log(u1)) * std::cos(2 * M_PI * u2);
}

}  // namespace

void Occluder::validate() const {
  if (!(finite(area_fraction) && area_fraction >= 0 && area_fraction <= 1))
    detail::fail("The occluder's area fraction must be in [0, 1], got ", area_fraction, ".");
  if (start_iteration < 0) detail::fail("The occluder's start iteration must be >= 0, got ", start_iteration, ".");
  if (!(finite(centre_x) && finite(centre_y)))
    detail::fail("The occluder's centre must be finite, got (", centre_x, ", ", centre_y, ").");
  if (!(finite(velocity_x_px) && finite(velocity_y_px)))
    detail::fail("The occluder's velocity must be finite, got (", velocity_x_px, ", ", velocity_y_px, ").");
  if (travel_iterations < 0)
    detail::fail("The occluder's travel must be >= 0 iterations, got ", travel_iterations, ".");
  if (grey > 255) detail::fail("The occluder's grey level must be 0..255 (or < 0: textured), got ", grey, ".");
}

Occluder paperOccluder() {
  Occluder o;
  o.area_fraction = 0.15;
  o.start_iteration = 10;
  o.centre_x = 1.2;
  o.centre_y = 0.65;
  o.velocity_x_px = -6;
  o.travel_iterations = 21;
  return o;
}

void Lighting::validate() const {
  if (!(finite(gain) && gain > 0 && gain <= 10)) detail::fail("The lighting gain must be in (0, 10], got ", gain, ".");
  if (!(finite(offset) && std::abs(offset) <= 255))
    detail::fail("The lighting offset must be within +-255 grey levels, got ", offset, ".");
  if (!(finite(ramp) && std::abs(ramp) <= 510))
    detail::fail("The lighting ramp must be within +-510 grey levels, got ", ramp, ".");
  if (start_iteration < 0) detail::fail("The lighting's start iteration must be >= 0, got ", start_iteration, ".");
}

void SensorNoise::validate() const {
  if (!(finite(sigma) && sigma >= 0 && sigma <= 128))
    detail::fail("The noise sigma must be in [0, 128] grey levels, got ", sigma, ".");
}

void MotionBlur::validate() const {
  if (!(finite(exposure_s) && exposure_s >= 0 && exposure_s <= 10))
    detail::fail("The exposure time must be in [0, 10] s, got ", exposure_s, ".");
  if (subframes < 1 || subframes > 64) detail::fail("The motion blur's sub-frames must be in 1..64, got ", subframes, ".");
}

void Perturbations::validate() const {
  occluder.validate();
  lighting.validate();
  noise.validate();
  illumination.validate();
  blur.validate();
}

namespace {

// The occluder's whole rectangle at `iteration`, before it is cut to the image.
cv::Rect unclipped(const Occluder& o, int iteration, int width, int height) {
  const double s = std::sqrt(o.area_fraction);
  const int w = std::max(1, static_cast<int>(std::lround(s * width)));
  const int h = std::max(1, static_cast<int>(std::lround(s * height)));
  const int moved = std::min(iteration - o.start_iteration, o.travel_iterations);
  const double cx = o.centre_x * width + o.velocity_x_px * moved, cy = o.centre_y * height + o.velocity_y_px * moved;
  return {static_cast<int>(std::lround(cx - w / 2.0)), static_cast<int>(std::lround(cy - h / 2.0)), w, h};
}

}  // namespace

cv::Rect occluderRect(const Occluder& o, int iteration, int width, int height) {
  if (o.area_fraction <= 0 || iteration < o.start_iteration) return {};
  return unclipped(o, iteration, width, height) & cv::Rect(0, 0, width, height);
}

void applyPerturbations(const Perturbations& p, int iteration, cv::Mat& image, cv::Mat& face, int channel) {
  if (channel < 0 || channel > 3) detail::fail("The perturbed channel must be 0 (grey) or 1..3 (R, G, B), got ", channel, ".");
  if (image.type() != CV_8UC1) detail::fail("Perturbations apply to 8-bit grey images.");
  const int w = image.cols, h = image.rows;
  const cv::Rect r = occluderRect(p.occluder, iteration, w, h);
  if (!r.empty()) {
    if (p.occluder.grey >= 0) {
      image(r).setTo(p.occluder.grey);
    } else {
      // The face is fixed to the occluder: it slides with it and is cut
      // where the occluder leaves the image.
      const cv::Rect u = unclipped(p.occluder, iteration, w, h);
      if (face.cols != u.width || face.rows != u.height) face = proceduralTexture(u.width, u.height, p.occluder.seed);
      face(r - u.tl()).copyTo(image(r));
    }
  }
  const bool light = p.lighting.active() && iteration >= p.lighting.start_iteration;
  if (!light && p.noise.sigma <= 0) return;
  // Channel 0 keeps the grey images' stream; each colour channel has its own.
  std::mt19937_64 g(p.noise.seed * 0x9E3779B97F4A7C15ull + static_cast<unsigned long long>(iteration) + 1 +
                    static_cast<unsigned long long>(channel) * 0xD1B54A32D192ED03ull);
  const double gain = light ? p.lighting.gain : 1, offset = light ? p.lighting.offset : 0,
               ramp = light ? p.lighting.ramp : 0;
  for (int v = 0; v < h; ++v) {
    std::uint8_t* row = image.ptr<std::uint8_t>(v);
    for (int u = 0; u < w; ++u) {
      double x = gain * row[u] + offset + ramp * (w > 1 ? static_cast<double>(u) / (w - 1) - 0.5 : 0.0);
      if (p.noise.sigma > 0) x += p.noise.sigma * normal(g);
      row[u] = static_cast<std::uint8_t>(std::clamp(std::lround(x), 0L, 255L));
    }
  }
}

}  // namespace histvs::sim
