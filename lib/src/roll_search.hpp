#pragma once
// The roll search's images (docs/derivation.md [roll-search]): a view kept
// to the disc inscribed in the image about the principal point, and the
// same view turned about the optical axis, which a camera rolled about its
// optical axis sees exactly, whatever the scene.
#include <cstdint>
#include <vector>

#include "histvs/camera.hpp"
#include "histvs/image_view.hpp"

namespace histvs::detail {

class RollDisc {
 public:
  RollDisc(const CameraParameters& camera, int width, int height);
  // What a camera turned by -roll_rad about its optical axis sees, bilinear,
  // mid-grey outside the inscribed disc; the view stays valid until the
  // next call.
  GreyView turned(const GreyView& image, double roll_rad);
  double radius() const { return radius_; }
  const CameraParameters& camera() const { return camera_; }

 private:
  CameraParameters camera_;
  int width_, height_;
  double radius_;
  std::vector<std::uint8_t> out_;
};

}  // namespace histvs::detail
