#pragma once
// Non-owning views of images held elsewhere (a cv::Mat, a camera buffer):
// the library never copies a frame to read it.
#include <cstddef>
#include <cstdint>

#include "histvs_kernels/types.hpp"

namespace histvs {

template <class T>
struct ImageView {
  const T* data = nullptr;
  int width = 0;
  int height = 0;
  std::ptrdiff_t stride = 0;  // in elements, >= width

  ImageView() = default;
  ImageView(const T* d, int w, int h, std::ptrdiff_t s = 0) : data(d), width(w), height(h), stride(s ? s : w) {}
  bool empty() const { return data == nullptr || width <= 0 || height <= 0; }
  const T& operator()(int u, int v) const { return data[static_cast<std::ptrdiff_t>(v) * stride + u]; }
};

using GreyView = ImageView<std::uint8_t>;
// Camera-frame depth Z in metres per pixel.
using DepthView = ImageView<float>;

inline kernels::GreyImage toKernel(const GreyView& v) { return {v.data, v.width, v.height, v.stride}; }

}  // namespace histvs
