#include "histvs/window_layout.hpp"

#include <cmath>

namespace histvs {

std::vector<WindowLayout::Axis> WindowLayout::makeAxis(int border, int extent, int cells, WindowShape shape,
                                                       double sigma) {
  const int n = extent - 2 * border;
  std::vector<Axis> axes(cells);
  for (int j = 0; j < cells; ++j) {
    Axis& a = axes[j];
    if (shape == WindowShape::cos2) {
      // docs/derivation.md [cos2-window]: centres at (j + 1) n / (G + 1) from the region's outer
      // pixel edge (border - 0.5), half-width s; neighbours overlap by half,
      // so the weights sum to one wherever two windows overlap.
      const double s = static_cast<double>(n) / (cells + 1);
      const double c = border - 0.5 + (j + 1) * s;
      a.begin = static_cast<int>(std::floor(c - s)) + 1;
      a.end = static_cast<int>(std::ceil(c + s));
      for (int u = a.begin; u < a.end; ++u) {
        const double t = (u - c) / s;
        const double cs = std::cos(M_PI * t / 2);
        a.w.push_back(cs * cs);
        a.dw.push_back(-(M_PI / (2 * s)) * std::sin(M_PI * t));
      }
    } else {
      // Equal cells, the remainder pixels spread evenly (docs/derivation.md section 3).
      a.begin = border + static_cast<int>(static_cast<long>(j) * n / cells);
      a.end = border + static_cast<int>(static_cast<long>(j + 1) * n / cells);
      const double c = 0.5 * (a.begin + a.end - 1);
      const double sd = sigma * (a.end - a.begin);
      for (int u = a.begin; u < a.end; ++u) {
        if (shape == WindowShape::cell) {
          a.w.push_back(1.0);
          a.dw.push_back(0.0);
        } else {
          const double d = u - c;
          const double w = std::exp(-d * d / (2 * sd * sd));
          a.w.push_back(w);
          a.dw.push_back(-d / (sd * sd) * w);
        }
      }
    }
  }
  // A cos2 window is summed in two halves, split where the next window of
  // its column starts (the last one: where the previous one ends), so that
  // threads may share a column of windows (kernels::Window::v_split).
  if (shape == WindowShape::cos2 && cells > 1)
    for (int j = 0; j < cells; ++j) axes[j].split = j + 1 < cells ? axes[j + 1].begin : axes[j - 1].end;
  return axes;
}

WindowLayout::WindowLayout(int width, int height, int border, int grid_x, int grid_y, WindowShape shape,
                           double gaussian_sigma)
    : u_axes_(makeAxis(border, width, grid_x, shape, gaussian_sigma)),
      v_axes_(makeAxis(border, height, grid_y, shape, gaussian_sigma)) {
  for (const Axis& av : v_axes_)
    for (const Axis& au : u_axes_)
      windows_.push_back(
          {au.begin, au.end, av.begin, av.end, au.w.data(), av.w.data(), au.dw.data(), av.dw.data(), av.split});
}

double WindowLayout::weight(int k, int u, int v) const {
  const kernels::Window& w = windows_[k];
  if (u < w.u_begin || u >= w.u_end || v < w.v_begin || v >= w.v_end) return 0.0;
  return w.wu[u - w.u_begin] * w.wv[v - w.v_begin];
}

}  // namespace histvs
