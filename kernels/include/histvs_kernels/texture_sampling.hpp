#pragma once
// Bilinear sampling of an 8-bit texture along a line on which the texture
// coordinates are a ratio of affine functions: sample m of the line is read
// at (tu, tv) = ((a0 + a1 m) / (d0 + d1 m), (b0 + b1 m) / (d0 + d1 m)), the
// form a homography takes along an image row (the planar renderer's inner
// loop). Texel centres sit at integer coordinates; coordinates are clamped
// to the texture's edges. Nothing here knows of cameras or poses.
#include <cstddef>
#include <cstdint>

namespace histvs::kernels {

// An 8-bit texture: `rows` rows of `cols` texels, `step` bytes apart.
struct TextureView {
  const std::uint8_t* data = nullptr;
  std::size_t step = 0;
  int cols = 0, rows = 0;
};

// The line's samples m in [first, last): tu = A / D, tv = B / D with
// A = a0 + a1 m, B = b0 + b1 m, D = d0 + d1 m; the sample's depth is no / D.
// The caller keeps D away from 0 over the run.
struct TextureLine {
  double a0 = 0, a1 = 0, b0 = 0, b1 = 0, d0 = 1, d1 = 0;
  double no = 1;
  int first = 0, last = 0;
};

// Where pixels' samples go, indexed by m: the depth (float) and the grey
// level rounded to 8 bits. (Supersamples go to a line of unrounded grey
// levels: sampleTextureGrey.)
struct TexturePixels {
  float* depth = nullptr;
  std::uint8_t* image = nullptr;
};

// Scalar references: each sample computed in double, one at a time, with
// no fused multiply-add.
void sampleTexturePixelsScalar(const TextureView& texture, const TextureLine& line, const TexturePixels& out);
void sampleTextureGreyScalar(const TextureView& texture, const TextureLine& line, double* grey);

// Vectorised (Highway, dispatched at run time like the other passes). On a
// target with fused multiply-adds (AVX2, AVX-512) every target gives the
// same bytes, within one grey level of the reference (the fused products
// round once); on the others, the reference's bytes. A texture narrower or
// lower than 2 texels, or too large for 32-bit offsets, takes the reference.
void sampleTexturePixels(const TextureView& texture, const TextureLine& line, const TexturePixels& out);
void sampleTextureGrey(const TextureView& texture, const TextureLine& line, double* grey);

}  // namespace histvs::kernels
