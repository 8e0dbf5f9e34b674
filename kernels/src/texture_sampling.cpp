// Scalar references of the texture sampling along a homography line.
#include <algorithm>
#include <cstddef>
#include <cstdint>

#include "histvs_kernels/texture_sampling.hpp"

namespace histvs::kernels {
namespace {

// Texel centres at integer coordinates, clamped at the texture's edges. The
// second tap's offsets are 0 on a one-texel-wide or -high texture so that it
// never reads outside.
struct BilinearSampler {
  const std::uint8_t* data;
  std::size_t step;
  int cols, rows;
  int du, dv;  // offset of the second tap: 1 and step, or 0 on a degenerate axis

  explicit BilinearSampler(const TextureView& t)
      : data(t.data),
        step(t.step),
        cols(t.cols),
        rows(t.rows),
        du(t.cols > 1 ? 1 : 0),
        dv(t.rows > 1 ? static_cast<int>(t.step) : 0) {}

  double operator()(double tu, double tv) const {
    tu = std::clamp(tu, 0.0, cols - 1.0);
    tv = std::clamp(tv, 0.0, rows - 1.0);
    const int u0 = std::min(static_cast<int>(tu), cols - 1 - du), v0 = std::min(static_cast<int>(tv), rows - 1 - (dv != 0));
    const double a = tu - u0, b = tv - v0;
    const std::uint8_t* p = data + v0 * step + u0;
    const double top = p[0] + a * (p[du] - p[0]);
    const double bottom = p[dv] + a * (p[dv + du] - p[dv]);
    return top + b * (bottom - top);
  }
};

}  // namespace

void sampleTexturePixelsScalar(const TextureView& texture, const TextureLine& line, const TexturePixels& out) {
  const BilinearSampler tex(texture);
  for (int m = line.first; m < line.last; ++m) {
    const double r = 1.0 / (line.d0 + line.d1 * m);
    const double g = tex((line.a0 + line.a1 * m) * r, (line.b0 + line.b1 * m) * r);
    out.depth[m] = static_cast<float>(line.no * r);
    // Grey levels lie in [0, 255]: adding 1/2 and truncating is lround.
    out.image[m] = static_cast<std::uint8_t>(g + 0.5);
  }
}

void sampleTextureGreyScalar(const TextureView& texture, const TextureLine& line, double* grey) {
  const BilinearSampler tex(texture);
  for (int m = line.first; m < line.last; ++m) {
    const double r = 1.0 / (line.d0 + line.d1 * m);
    grey[m] = tex((line.a0 + line.a1 * m) * r, (line.b0 + line.b1 * m) * r);
  }
}

}  // namespace histvs::kernels
