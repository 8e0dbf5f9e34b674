#include "histvs_kernels/photometric_pass.hpp"

#include <algorithm>
#include <cmath>

#include "histvs_kernels/gradient.hpp"

namespace histvs::kernels {

namespace {

inline double depthAt(const Depth& d, int u, int v) {
  return d.data ? d.data[static_cast<std::ptrdiff_t>(v) * d.stride + u] : d.constant_z;
}

// Visits every pixel inside the border with its error and its L_I row.
template <class Visit>
void forEachPixel(const PhotometricPassInput& in, Visit&& visit) {
  const Intrinsics& cam = in.camera;
  const GreyImage& gimg = in.gradient_from_desired ? in.desired : in.current;
  for (int v = in.border; v < in.current.height - in.border; ++v) {
    const double y = (v - cam.v0) / cam.py;
    const std::uint8_t* cur = in.current.data + static_cast<std::ptrdiff_t>(v) * in.current.stride;
    const std::uint8_t* des = in.desired.data + static_cast<std::ptrdiff_t>(v) * in.desired.stride;
    for (int u = in.border; u < in.current.width - in.border; ++u) {
      const double x = (u - cam.u0) / cam.px;
      const double iz = 1.0 / depthAt(in.depth, u, v);
      const PixelGradient gr = gradientAt(gimg.data, gimg.stride, u, v, in.gradient);
      const double ix = gr.du * cam.px, iy = gr.dv * cam.py;
      const double li[6] = {ix * iz,
                            iy * iz,
                            -(x * ix + y * iy) * iz,
                            -x * y * ix - (1 + y * y) * iy,
                            (1 + x * x) * ix + x * y * iy,
                            -y * ix + x * iy};
      visit(li, static_cast<double>(cur[u]) - static_cast<double>(des[u]));
    }
  }
}

}  // namespace

void photometricPassScalar(const PhotometricPassInput& in, PhotometricNormalEquations* out) {
  *out = PhotometricNormalEquations{};
  forEachPixel(in, [&](const double* li, double e) {
    for (int r = 0; r < 6; ++r) {
      out->g[r] += li[r] * e;
      for (int c = r; c < 6; ++c) out->H[r * 6 + c] += li[r] * li[c];
    }
    out->sum_squared_error += e * e;
    ++out->pixel_count;
  });
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < r; ++c) out->H[r * 6 + c] = out->H[c * 6 + r];
}

void photometricErrorHistogramScalar(const PhotometricPassInput& in, PhotometricErrorHistogram* out) {
  *out = PhotometricErrorHistogram{};
  for (int v = in.border; v < in.current.height - in.border; ++v) {
    const std::uint8_t* cur = in.current.data + static_cast<std::ptrdiff_t>(v) * in.current.stride;
    const std::uint8_t* des = in.desired.data + static_cast<std::ptrdiff_t>(v) * in.desired.stride;
    for (int u = in.border; u < in.current.width - in.border; ++u) {
      ++out->count[cur[u] - des[u] + 255];
      ++out->pixel_count;
    }
  }
}

void addErrorHistogram(const PhotometricErrorHistogram& part, PhotometricErrorHistogram* total) {
  for (int i = 0; i < kErrorLevels; ++i) total->count[i] += part.count[i];
  total->pixel_count += part.pixel_count;
}

namespace {

// Element k (0-based) of the sorted values whose counts are count[0 .. n).
int orderStatistic(const long* count, int n, long k) {
  long seen = 0;
  for (int i = 0; i < n; ++i) {
    seen += count[i];
    if (seen > k) return i;
  }
  return n - 1;
}

}  // namespace

TukeyScale tukeyScale(const PhotometricErrorHistogram& h) {
  TukeyScale s;
  const long n = h.pixel_count;
  if (n <= 0) return s;
  long count[kErrorLevels];
  for (int i = 0; i < kErrorLevels; ++i) count[i] = h.count[i];
  const int med = orderStatistic(count, kErrorLevels, n / 2) - 255;
  // |e - med| = d gathers the errors med - d and med + d.
  for (int d = 0; d < kErrorLevels; ++d) {
    const int lo = med - d + 255, hi = med + d + 255;
    count[d] = (lo >= 0 && lo < kErrorLevels ? h.count[lo] : 0) + (d > 0 && hi < kErrorLevels ? h.count[hi] : 0);
  }
  return tukeyScale(med, orderStatistic(count, kErrorLevels, n / 2));
}

TukeyScale tukeyScale(int median, int mad) {
  TukeyScale s;
  s.median = median;
  s.mad = mad;
  s.cut = 4.685 * std::max(1.4826 * s.mad, 1.0);
  return s;
}

void photometricScaleCountsScalar(const PhotometricPassInput& in, int median, int mad, TukeyScaleCounts* out) {
  *out = TukeyScaleCounts{};
  out->median = median;
  out->mad = mad;
  for (int v = in.border; v < in.current.height - in.border; ++v) {
    const std::uint8_t* cur = in.current.data + static_cast<std::ptrdiff_t>(v) * in.current.stride;
    const std::uint8_t* des = in.desired.data + static_cast<std::ptrdiff_t>(v) * in.desired.stride;
    for (int u = in.border; u < in.current.width - in.border; ++u) {
      const int e = cur[u] - des[u], d = std::abs(e - median);
      out->below_median += e < median;
      out->up_to_median += e <= median;
      out->below_mad += d < mad;
      out->up_to_mad += d <= mad;
      ++out->pixel_count;
    }
  }
}

bool scaleHolds(const TukeyScaleCounts& c) {
  const long k = c.pixel_count / 2;
  return c.pixel_count > 0 && c.below_median <= k && k < c.up_to_median && c.below_mad <= k && k < c.up_to_mad;
}

void robustPhotometricPassScalar(const PhotometricPassInput& in, const TukeyScale& scale,
                                 PhotometricNormalEquations* out) {
  *out = PhotometricNormalEquations{};
  forEachPixel(in, [&](const double* li, double e) {
    const double r = (e - scale.median) / scale.cut;
    const double w = std::abs(r) < 1 ? (1 - r * r) * (1 - r * r) : 0.0;
    for (int a = 0; a < 6; ++a) {
      out->g[a] += w * e * li[a];
      for (int b = a; b < 6; ++b) out->H[a * 6 + b] += w * li[a] * li[b];
    }
    out->sum_squared_error += e * e;
    ++out->pixel_count;
  });
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < r; ++c) out->H[r * 6 + c] = out->H[c * 6 + r];
}

std::size_t photometricPixelCount(const PhotometricPassInput& in) {
  const int w = in.current.width - 2 * in.border, h = in.current.height - 2 * in.border;
  return w > 0 && h > 0 ? static_cast<std::size_t>(w) * static_cast<std::size_t>(h) : 0;
}

void photometricInteractionScalar(const PhotometricPassInput& in, double* L, double* e) {
  std::size_t n = 0;
  forEachPixel(in, [&](const double* li, double err) {
    for (int j = 0; j < 6; ++j) L[n * 6 + j] = li[j];
    e[n++] = err;
  });
}

}  // namespace histvs::kernels
