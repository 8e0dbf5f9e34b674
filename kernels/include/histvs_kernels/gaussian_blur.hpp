#pragma once
// Separable Gaussian smoothing of an 8-bit image, for coarse-to-fine servoing
// (both images pre-filtered in a first phase: the paper's s. IV-5). The
// taps are exp(-k^2 / (2 sigma^2)) for |k| <= ceil(3 sigma), normalised;
// the border is replicated; results are rounded to the nearest grey level.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "histvs_kernels/types.hpp"

namespace histvs::kernels {

// The normalised taps, 2 * ceil(3 sigma) + 1 of them; sigma > 0.
std::vector<float> gaussianTaps(double sigma);

// Writes the smoothed `in` to `out` (out_stride elements per row, the same
// width and height). `scratch` is of at least in.width * in.height
// floats, so that a caller that keeps it allocates nothing per frame.
void gaussianBlur(const GreyImage& in, const std::vector<float>& taps, float* scratch, std::uint8_t* out,
                  std::ptrdiff_t out_stride);

}  // namespace histvs::kernels
