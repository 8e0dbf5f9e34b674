#pragma once
// Chromaticity planes from the R, G, B planes of a colour image
// (docs/derivation.md [chromaticity-planes]): two 8-bit planes that a gain
// on the light leaves unchanged, for the colour histogram feature to bin
// like grey levels.
//
//   rg: r = R / (R + G + B), g = G / (R + G + B), each times 255 and
//       rounded; a black pixel (R + G + B = 0) is grey, 85 and 85.
//   hs: hue, a full turn over 0..255 (256 wraps to 0), and saturation
//       (max - min) / max times 255, rounded; an achromatic pixel has hue
//       and saturation 0.
//
// Quotients are single IEEE float divisions of exact integers, rounded by
// adding 1/2 and truncating, so that the scalar reference and every SIMD
// target give the same bytes.
#include <cstddef>
#include <cstdint>

#include "histvs_kernels/types.hpp"

namespace histvs::kernels {

enum class ChromaticitySpace : int {
  rg = 0,  // normalised r and g
  hs = 1,  // hue and saturation
};

// Three planes of one size, row r of each at data + r * stride.
struct ColourImage {
  const std::uint8_t* r = nullptr;
  const std::uint8_t* g = nullptr;
  const std::uint8_t* b = nullptr;
  int width = 0;
  int height = 0;
  std::ptrdiff_t stride = 0;
};

// Writes the two planes (width x height each, row r at first + r *
// out_stride and second + r * out_stride). Scalar reference.
void chromaticityScalar(const ColourImage& in, ChromaticitySpace space, std::uint8_t* first, std::uint8_t* second,
                        std::ptrdiff_t out_stride);
// Vectorised (Highway, dispatched at run time like the other passes); the
// same bytes. Never allocates.
void chromaticity(const ColourImage& in, ChromaticitySpace space, std::uint8_t* first, std::uint8_t* second,
                  std::ptrdiff_t out_stride);

}  // namespace histvs::kernels
