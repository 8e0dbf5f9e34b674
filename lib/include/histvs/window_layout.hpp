#pragma once
// The weighting windows of a histogram grid (docs/derivation.md [gaussian-window], [cos2-window]), laid out
// over the active region of the image (the image less its border). All
// shapes are separable, w(u, v) = wu(u) wv(v), which is what the kernels take.
#include <vector>

#include "histvs/names.hpp"
#include "histvs/stage_options.hpp"
#include "histvs_kernels/histogram_pass.hpp"

namespace histvs {

class WindowLayout {
 public:
  // gaussian_sigma: the Gaussian's standard deviation as a fraction of the
  // cell size along each axis. The caller validates the arguments.
  WindowLayout(int width, int height, int border, int grid_x, int grid_y, WindowShape shape, double gaussian_sigma);

  // windows() points into the axis tables: moving keeps them valid, copying would not.
  WindowLayout(const WindowLayout&) = delete;
  WindowLayout& operator=(const WindowLayout&) = delete;
  WindowLayout(WindowLayout&&) = default;
  WindowLayout& operator=(WindowLayout&&) = default;

  const std::vector<kernels::Window>& windows() const { return windows_; }
  int count() const { return static_cast<int>(windows_.size()); }
  // Weight of window k at pixel (u, v); zero outside its rectangle.
  double weight(int k, int u, int v) const;

 private:
  struct Axis {
    int begin = 0, end = 0;
    int split = 0;  // the window's split along this axis (kernels::Window::v_split), 0 for none
    std::vector<double> w, dw;
  };
  static std::vector<Axis> makeAxis(int border, int extent, int cells, WindowShape shape, double sigma);

  std::vector<Axis> u_axes_, v_axes_;
  std::vector<kernels::Window> windows_;
};

}  // namespace histvs
