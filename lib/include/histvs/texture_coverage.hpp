#pragma once
// How much of an image carries no texture: the fraction of its tiles whose
// grey levels span at most `max_range` levels. A camera that has left its
// scene sees the background (or nothing) where the scene was; this is what
// the servo's scene-lost rule watches (docs/derivation.md [scene-lost]).
#include "histvs/image_view.hpp"

namespace histvs {

struct TextureCoverageOptions {
  int tile = 16;      // tile side in pixels; the image's partial tiles at its right and bottom are left out
  int max_range = 1;  // a tile whose max - min grey level is at most this has no texture
  void validate() const;
};

// Fraction in [0, 1] of the whole tiles without texture. Throws
// InvalidArgument when the image is empty or smaller than one tile.
double untexturedFraction(const GreyView& image, const TextureCoverageOptions& options = {});

}  // namespace histvs
