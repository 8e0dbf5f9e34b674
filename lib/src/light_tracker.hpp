#pragma once
// Tracks a change of light during a run, frame to frame (docs/derivation.md
// section 9, [light-tracking]). Between two consecutive frames of a servo
// the camera moves a few pixels, so the cells of a coarse grid see the
// same part of the scene in both: a change of exposure or lighting then
// moves every cell's mean and spread by one affine law, while a shadow or
// an occluder that enters moves a few cells by their own. A robust fit over
// the cells finds the law and leaves those few out, which neither image's
// percentiles can do. Private to the library.
#include <array>
#include <cstdint>
#include <vector>

namespace histvs::detail {

// y = gain g + offset + slope_u u + slope_v v, with (u, v) the pixel's
// position scaled to [-1, 1] across the image: a gain, an offset and a
// planar gradient of light.
struct LightMap {
  double gain = 1, offset = 0, slope_u = 0, slope_v = 0;
  double at(double g, double u, double v) const { return gain * g + offset + slope_u * u + slope_v * v; }
  // this after `first`: first maps a frame to the previous one, this maps
  // the previous one onward.
  LightMap after(const LightMap& first) const;
  bool identity() const { return gain == 1 && offset == 0 && slope_u == 0 && slope_v == 0; }
};

class LightTracker {
 public:
  // Forgets every frame seen (a new desired image, a new run).
  void reset();
  // Takes the next frame (w x h, contiguous) and updates the map from it
  // to the frame before the first change.
  void observe(const std::uint8_t* image, int w, int h);
  // Whether a change of light has been seen since the reset.
  bool changed() const { return changed_; }
  // Whether a frame has been observed since the reset.
  bool started() const { return have_previous_; }
  // From the last frame observed to the last frame before the first change.
  const LightMap& map() const { return map_; }

 private:
  struct Cells {
    std::vector<double> quantile;  // per cell, kQuantiles of its grey levels; -1 where unusable
  };
  Cells cells(const std::uint8_t* image, int w, int h);
  // The law from `from` to `to`; false when too few cells are usable.
  static bool fit(const Cells& from, const Cells& to, LightMap& law);

  Cells previous_;
  // Scratch of cells(), kept between frames: each cell's grey-level
  // histogram and each column's cell.
  std::vector<std::array<int, 256>> histogram_;
  std::vector<int> column_;
  bool have_previous_ = false, changed_ = false;
  LightMap map_;
};

}  // namespace histvs::detail
