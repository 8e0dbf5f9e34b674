#pragma once
// Plain data shared by the kernel passes. The kernels layer knows nothing of
// the library above it: everything arrives as pointers, sizes and numbers.
#include <cstddef>
#include <cstdint>

namespace histvs::kernels {

// Pinhole intrinsics in pixels (docs/derivation.md [pinhole]).
struct Intrinsics {
  double px = 0, py = 0, u0 = 0, v0 = 0;
};

// A read-only 8-bit image: row r starts at data + r * stride.
struct GreyImage {
  const std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  std::ptrdiff_t stride = 0;
};

// Depth of the scene point seen at each pixel, in metres. When `data` is null
// every pixel has depth `constant_z` (the paper's assumption); otherwise
// depth(u, v) = data[v * stride + u], same size as the image.
struct Depth {
  const float* data = nullptr;
  std::ptrdiff_t stride = 0;
  double constant_z = 1.0;
};

enum class GradientFilter : int {
  central = 0,  // (I[u+1] - I[u-1]) / 2
  sobel = 1,    // 3 x 3 Sobel, normalised by 1/8
  visp7 = 2,    // ViSP's 7-tap derivative filter (vpImageFilter::derivativeFilterX)
};

// How a histogram's derivative with respect to the camera motion is formed.
enum class JacobianForm : int {
  spline = 0,  // differentiate the spline through the image gradient (the paper)
  kernel = 1,  // move the derivative onto the window weights (docs/derivation.md [kernel-form])
};

// How far a filter reaches from the centre pixel.
constexpr int gradientRadius(GradientFilter f) {
  return f == GradientFilter::visp7 ? 3 : 1;
}

}  // namespace histvs::kernels
