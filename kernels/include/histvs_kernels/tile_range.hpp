#pragma once
// Tiles without texture: the count of whole t x t tiles of an image whose
// grey levels span at most `max_range` levels (max - min). The partial
// tiles at the right and bottom edges are left out. The servo's scene-lost
// rule runs this every frame (docs/derivation.md [scene-lost]).
#include "histvs_kernels/types.hpp"

namespace histvs::kernels {

// Scalar reference. tile >= 1; returns 0 for an image smaller than a tile.
long flatTileCountScalar(const GreyImage& image, int tile, int max_range);
// Vectorised (Highway, dispatched at run time like the other passes); the
// same count. Never allocates.
long flatTileCount(const GreyImage& image, int tile, int max_range);

}  // namespace histvs::kernels
