#include "roll_search.hpp"

#include <algorithm>
#include <cmath>

#include "histvs/error.hpp"

namespace histvs::detail {

RollDisc::RollDisc(const CameraParameters& camera, int width, int height)
    : camera_(camera), width_(width), height_(height) {
  // Two pixels inside the image, so that a turned pixel's bilinear
  // neighbours are always in it.
  radius_ = std::min({camera.u0, camera.v0, width - 1 - camera.u0, height - 1 - camera.v0}) - 2;
  if (!(radius_ >= 8))
    fail("The roll search needs the principal point at least 10 pixels inside the image, got (", camera.u0, ", ",
         camera.v0, ") in ", width, " x ", height, ".");
  out_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
}

GreyView RollDisc::turned(const GreyView& image, double roll_rad) {
  if (image.width != width_ || image.height != height_)
    fail("The roll search was built for ", width_, " x ", height_, " images, got ", image.width, " x ", image.height,
         ".");
  // [roll-search]: the pixel at normalised x shows what the unturned camera
  // sees at R(-roll) x.
  const double c = std::cos(roll_rad), s = std::sin(-roll_rad);
  const double r2 = radius_ * radius_;
  for (int v = 0; v < height_; ++v) {
    for (int u = 0; u < width_; ++u) {
      std::uint8_t& o = out_[static_cast<std::size_t>(v) * static_cast<std::size_t>(width_) + u];
      const double du = u - camera_.u0, dv = v - camera_.v0;
      if (du * du + dv * dv >= r2) {
        o = 128;
        continue;
      }
      const double x = du / camera_.px, y = dv / camera_.py;
      // Clamped: with px != py a turn keeps the normalised radius, not the pixels'.
      const double su = std::clamp((c * x - s * y) * camera_.px + camera_.u0, 0.0, width_ - 1.001);
      const double sv = std::clamp((s * x + c * y) * camera_.py + camera_.v0, 0.0, height_ - 1.001);
      const int u0 = static_cast<int>(std::floor(su)), v0 = static_cast<int>(std::floor(sv));
      const double fu = su - u0, fv = sv - v0;
      const double top = (1 - fu) * image(u0, v0) + fu * image(u0 + 1, v0);
      const double bottom = (1 - fu) * image(u0, v0 + 1) + fu * image(u0 + 1, v0 + 1);
      o = static_cast<std::uint8_t>(std::clamp(std::lround((1 - fv) * top + fv * bottom), 0L, 255L));
    }
  }
  return GreyView(out_.data(), width_, height_);
}

}  // namespace histvs::detail
