#pragma once
// Image derivatives in pixel units, dI/du and dI/dv, at one pixel, for 8-bit
// or float intensities. The caller keeps the filter's reach
// (gradientRadius) inside the image.
#include <cstddef>

#include "histvs_kernels/types.hpp"

namespace histvs::kernels {

struct PixelGradient {
  double du = 0;
  double dv = 0;
};

template <class Pixel>
PixelGradient gradientAt(const Pixel* data, std::ptrdiff_t stride, int u, int v, GradientFilter filter) {
  auto at = [&](int uu, int vv) -> double { return data[static_cast<std::ptrdiff_t>(vv) * stride + uu]; };
  switch (filter) {
    case GradientFilter::central:
      return {(at(u + 1, v) - at(u - 1, v)) * 0.5, (at(u, v + 1) - at(u, v - 1)) * 0.5};
    case GradientFilter::sobel: {
      const double du = (at(u + 1, v - 1) + 2 * at(u + 1, v) + at(u + 1, v + 1)) -
                        (at(u - 1, v - 1) + 2 * at(u - 1, v) + at(u - 1, v + 1));
      const double dv = (at(u - 1, v + 1) + 2 * at(u, v + 1) + at(u + 1, v + 1)) -
                        (at(u - 1, v - 1) + 2 * at(u, v - 1) + at(u + 1, v - 1));
      return {du / 8.0, dv / 8.0};
    }
    case GradientFilter::visp7: {
      // Taps 2047, 913, 112 over 8418: a unit ramp gives exactly 1.
      auto d = [&](int su, int sv) {
        return 2047.0 * (at(u + su, v + sv) - at(u - su, v - sv)) +
               913.0 * (at(u + 2 * su, v + 2 * sv) - at(u - 2 * su, v - 2 * sv)) +
               112.0 * (at(u + 3 * su, v + 3 * sv) - at(u - 3 * su, v - 3 * sv));
      };
      return {d(1, 0) / 8418.0, d(0, 1) / 8418.0};
    }
  }
  return {};
}

}  // namespace histvs::kernels
