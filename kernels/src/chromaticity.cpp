#include "histvs_kernels/chromaticity.hpp"

#include <algorithm>

namespace histvs::kernels {

namespace {

std::uint8_t rounded(float q) { return static_cast<std::uint8_t>(static_cast<int>(q + 0.5f)); }

void rgPixel(int r, int g, int b, std::uint8_t& out_r, std::uint8_t& out_g) {
  const int s = r + g + b;
  if (s == 0) {
    out_r = out_g = 85;
    return;
  }
  out_r = rounded(static_cast<float>(255 * r) / static_cast<float>(s));
  out_g = rounded(static_cast<float>(255 * g) / static_cast<float>(s));
}

// Hue in sixths of a turn: base + (x - y) / c with the sextant of the
// largest channel (red first, then green, on ties); times 256 / 6.
void hsPixel(int r, int g, int b, std::uint8_t& out_h, std::uint8_t& out_s) {
  const int hi = std::max({r, g, b}), lo = std::min({r, g, b}), c = hi - lo;
  if (c == 0) {
    out_h = out_s = 0;
    return;
  }
  int sixths;
  if (hi == r)
    sixths = g - b + (g < b ? 6 * c : 0);
  else if (hi == g)
    sixths = b - r + 2 * c;
  else
    sixths = r - g + 4 * c;
  const float h = static_cast<float>(256 * sixths) / static_cast<float>(6 * c);
  out_h = static_cast<std::uint8_t>(static_cast<int>(h + 0.5f) & 255);
  out_s = rounded(static_cast<float>(255 * c) / static_cast<float>(hi));
}

}  // namespace

void chromaticityScalar(const ColourImage& in, ChromaticitySpace space, std::uint8_t* first, std::uint8_t* second,
                        std::ptrdiff_t out_stride) {
  for (int v = 0; v < in.height; ++v) {
    const std::ptrdiff_t i = v * in.stride, o = v * out_stride;
    for (int u = 0; u < in.width; ++u) {
      if (space == ChromaticitySpace::rg)
        rgPixel(in.r[i + u], in.g[i + u], in.b[i + u], first[o + u], second[o + u]);
      else
        hsPixel(in.r[i + u], in.g[i + u], in.b[i + u], first[o + u], second[o + u]);
    }
  }
}

}  // namespace histvs::kernels
