// Scalar references of the texture sampling along a homography line.
#include <algorithm>

#include "histvs_kernels/texture_sampling.hpp"
#include "texture_sampler.hpp"

namespace histvs::kernels {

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
