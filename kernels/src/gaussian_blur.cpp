#include "histvs_kernels/gaussian_blur.hpp"

#include <algorithm>
#include <cmath>

namespace histvs::kernels {

std::vector<float> gaussianTaps(double sigma) {
  const int r = static_cast<int>(std::ceil(3 * sigma));
  std::vector<double> w(static_cast<std::size_t>(2 * r + 1));
  double sum = 0;
  for (int k = -r; k <= r; ++k) sum += w[static_cast<std::size_t>(k + r)] = std::exp(-0.5 * k * k / (sigma * sigma));
  std::vector<float> taps(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) taps[i] = static_cast<float>(w[i] / sum);
  return taps;
}

void gaussianBlur(const GreyImage& in, const std::vector<float>& taps, float* scratch, std::uint8_t* out,
                  std::ptrdiff_t out_stride) {
  const int w = in.width, h = in.height, r = static_cast<int>(taps.size() / 2);
  // Vertical pass into the float scratch: for each output row, a weighted
  // sum of whole input rows, which the compiler vectorises along u.
  for (int v = 0; v < h; ++v) {
    float* dst = scratch + static_cast<std::ptrdiff_t>(v) * w;
    std::fill(dst, dst + w, 0.0f);
    for (int k = -r; k <= r; ++k) {
      const std::uint8_t* src = in.data + static_cast<std::ptrdiff_t>(std::clamp(v + k, 0, h - 1)) * in.stride;
      const float t = taps[static_cast<std::size_t>(k + r)];
      for (int u = 0; u < w; ++u) dst[u] += t * static_cast<float>(src[u]);
    }
  }
  // Horizontal pass, replicating the first and last columns.
  for (int v = 0; v < h; ++v) {
    const float* src = scratch + static_cast<std::ptrdiff_t>(v) * w;
    std::uint8_t* dst = out + static_cast<std::ptrdiff_t>(v) * out_stride;
    for (int u = 0; u < w; ++u) {
      float s = 0;
      if (u >= r && u + r < w) {
        for (int k = -r; k <= r; ++k) s += taps[static_cast<std::size_t>(k + r)] * src[u + k];
      } else {
        for (int k = -r; k <= r; ++k) s += taps[static_cast<std::size_t>(k + r)] * src[std::clamp(u + k, 0, w - 1)];
      }
      dst[u] = static_cast<std::uint8_t>(std::clamp(std::lround(s), 0L, 255L));
    }
  }
}

}  // namespace histvs::kernels
