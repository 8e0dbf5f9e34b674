// Scalar reference against vectorised kernel passes, one thread, on a
// deterministic textured image. Registers
//   kernel/histogram/impl:{scalar,simd}/size:WxH/grid:5/bins:B/form:{spline,kernel}
//   kernel/{photometric,photometric_robust,photometric_robust_checked,photometric_error_histogram,
//           photometric_scale_counts}/impl:{scalar,simd}/size:WxH[/gradient:visp7]
//   kernel/texture_sampling/impl:{scalar,simd}/size:WxH/view:{magnified,rotated}
// The spline form runs on hard cells (the paper's setting), the kernel form
// on the half-overlapping cos^2 windows it needs (docs/derivation.md
// [cos2-window], [boundary-term]); constant Z, central-difference gradient.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "histvs_kernels/histogram_pass.hpp"
#include "histvs_kernels/photometric_pass.hpp"
#include "histvs_kernels/simd.hpp"
#include "histvs_kernels/texture_sampling.hpp"

namespace histvs::kernels {
namespace {

// A smooth pattern plus fine detail, so that both long runs of one level and
// pixel-to-pixel changes occur, as in rendered scenes.
std::vector<std::uint8_t> texture(int width, int height, double phase) {
  std::vector<std::uint8_t> img(static_cast<std::size_t>(width) * height);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const std::uint32_t h = (static_cast<std::uint32_t>(v) * 73856093U) ^ (static_cast<std::uint32_t>(u) * 19349663U);
      const double value = 128 + 80 * std::sin(u / 17.0 + phase) * std::cos(v / 23.0) +
                           30 * std::sin((u - 2 * v) / 5.0) + static_cast<double>(h % 21) - 10;
      img[static_cast<std::size_t>(v) * width + u] =
          static_cast<std::uint8_t>(std::lround(std::fmin(255.0, std::fmax(0.0, value))));
    }
  return img;
}

struct Axis {
  int begin = 0, end = 0;
  std::vector<double> w, dw;
};

// `cells` window axes over [border, size - border): equal hard cells, or the
// cos^2 windows of docs/derivation.md [cos2-window] (centres
// border - 1/2 + (k + 1) s, half-width s = n / (G + 1)).
std::vector<Axis> axes(int size, int border, int cells, bool cos2) {
  const int n = size - 2 * border;
  std::vector<Axis> out;
  for (int k = 0; k < cells; ++k) {
    Axis a;
    if (cos2) {
      const double reach = static_cast<double>(n) / (cells + 1);
      const double centre = border - 0.5 + (k + 1) * reach;
      const double s = std::numbers::pi / (2 * reach);
      a.begin = std::max(border, static_cast<int>(std::floor(centre - reach)) + 1);
      a.end = std::min(border + n, static_cast<int>(std::ceil(centre + reach)));
      for (int u = a.begin; u < a.end; ++u) {
        a.w.push_back(std::cos(s * (u - centre)) * std::cos(s * (u - centre)));
        a.dw.push_back(-s * std::sin(2 * s * (u - centre)));
      }
    } else {
      a.begin = border + k * n / cells;
      a.end = border + (k + 1) * n / cells;
      a.w.assign(static_cast<std::size_t>(a.end - a.begin), 1.0);
      a.dw.assign(a.w.size(), 0.0);
    }
    out.push_back(std::move(a));
  }
  return out;
}

struct HistogramSetup {
  std::vector<std::uint8_t> image;
  std::vector<Axis> u_axes, v_axes;
  std::vector<Window> windows;
  HistogramPassInput in;
  std::vector<double> table;
  std::vector<float> scratch;

  HistogramSetup(int width, int height, int grid, int bins, JacobianForm form)
      : image(texture(width, height, 0.0)),
        u_axes(axes(width, 1, grid, form == JacobianForm::kernel)),
        v_axes(axes(height, 1, grid, form == JacobianForm::kernel)) {
    for (const Axis& av : v_axes)
      for (const Axis& au : u_axes)
        windows.push_back({au.begin, au.end, av.begin, av.end, au.w.data(), av.w.data(), au.dw.data(), av.dw.data()});
    in.image = {image.data(), width, height, width};
    in.depth.constant_z = 1.0;
    in.camera = {1.1 * width, 1.1 * width, (width - 1) / 2.0, (height - 1) / 2.0};
    in.gradient = GradientFilter::central;
    in.form = form;
    in.bins = bins;
    in.windows = windows.data();
    in.window_count = static_cast<int>(windows.size());
    table.resize(tableSize(in));
    scratch.resize(histogramScratchFloats(in));
  }
};

void histogramBench(benchmark::State& state, bool simd, int width, int height, int grid, int bins,
                    JacobianForm form) {
  HistogramSetup s(width, height, grid, bins, form);
  for (auto _ : state) {
    if (simd)
      histogramPass(s.in, s.table.data(), s.scratch.data());
    else
      histogramPassScalar(s.in, s.table.data());
    benchmark::DoNotOptimize(s.table.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(width) * height);
  if (simd) state.SetLabel(activeTarget());
}

// The photometric passes on the same pair of images. Plain: the normal
// equations. Robust: the error histogram, its Tukey scale and the weighted
// normal equations, what a robust frame costs. The current image covers a
// fifth of the view with a flat occluder, as paper-occlusion does.
// robust: the error histogram, its scale, the weighted pass. checked: the
// counts that check last frame's scale, which held (photometric_pass.hpp),
// then the weighted pass. scale_counts: those counts alone.
enum class PhotometricKind { plain, robust, checked, error_histogram, scale_counts };

void photometricBench(benchmark::State& state, bool simd, int width, int height, PhotometricKind kind,
                      GradientFilter filter) {
  std::vector<std::uint8_t> current = texture(width, height, 0.3);
  const std::vector<std::uint8_t> desired = texture(width, height, 0.0);
  for (int v = 0; v < 2 * height / 5; ++v)
    std::fill(current.begin() + static_cast<std::ptrdiff_t>(v) * width,
              current.begin() + static_cast<std::ptrdiff_t>(v) * width + width / 2, std::uint8_t{250});
  PhotometricPassInput in;
  in.current = {current.data(), width, height, width};
  in.desired = {desired.data(), width, height, width};
  in.depth.constant_z = 1.0;
  in.camera = {1.1 * width, 1.1 * width, (width - 1) / 2.0, (height - 1) / 2.0};
  in.gradient = filter;
  // The library's border for ViSP's filter, the filter's reach otherwise.
  in.border = filter == GradientFilter::visp7 ? 10 : gradientRadius(filter);
  std::vector<float> scratch(photometricScratchFloats(in));
  PhotometricNormalEquations out;
  PhotometricErrorHistogram histogram;
  photometricErrorHistogramScalar(in, &histogram);
  const TukeyScale guess = tukeyScale(histogram);
  TukeyScaleCounts counts;
  for (auto _ : state) {
    if (kind == PhotometricKind::checked || kind == PhotometricKind::scale_counts) {
      const int median = static_cast<int>(guess.median), mad = static_cast<int>(guess.mad);
      if (simd)
        photometricScaleCounts(in, median, mad, &counts);
      else
        photometricScaleCountsScalar(in, median, mad, &counts);
      if (!scaleHolds(counts)) state.SkipWithError("the image's own scale did not hold");
      if (kind == PhotometricKind::checked) {
        if (simd)
          robustPhotometricPass(in, tukeyScale(median, mad), &out, scratch.data());
        else
          robustPhotometricPassScalar(in, tukeyScale(median, mad), &out);
      }
    } else if (kind != PhotometricKind::plain) {
      if (simd)
        photometricErrorHistogram(in, &histogram);
      else
        photometricErrorHistogramScalar(in, &histogram);
    }
    if (kind == PhotometricKind::robust) {
      const TukeyScale scale = tukeyScale(histogram);
      if (simd)
        robustPhotometricPass(in, scale, &out, scratch.data());
      else
        robustPhotometricPassScalar(in, scale, &out);
    } else if (kind == PhotometricKind::plain) {
      if (simd)
        photometricPass(in, &out, scratch.data());
      else
        photometricPassScalar(in, &out);
    }
    benchmark::DoNotOptimize(&out);
    benchmark::DoNotOptimize(&histogram);
    benchmark::DoNotOptimize(&counts);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(width) * height);
  if (simd) state.SetLabel(activeTarget());
}

// A width x height view of a 1024 x 768 texture, one line per image row, as
// the planar renderer draws a plane: `rotated` turns the view by 30 deg
// about its centre (the taps then come by gathers), `magnified` shows 0.7
// texels per pixel along the rows, under a slight perspective.
void textureSamplingBench(benchmark::State& state, bool simd, int width, int height, bool rotated) {
  const int cols = 1024, rows = 768;
  const std::vector<std::uint8_t> texels = texture(cols, rows, 0.3);
  const TextureView tex{texels.data(), static_cast<std::size_t>(cols), cols, rows};
  std::vector<float> depth(static_cast<std::size_t>(width));
  std::vector<std::uint8_t> image(static_cast<std::size_t>(width));
  const double c = rotated ? std::cos(std::numbers::pi / 6) : 1.0, s = rotated ? std::sin(std::numbers::pi / 6) : 0.0;
  for (auto _ : state) {
    for (int v = 0; v < height; ++v) {
      const double y = v - height / 2.0;
      const double d0 = 1.0, d1 = rotated ? 0.0 : 1e-5;
      TextureLine line{(512 - 0.7 * (c * width / 2.0 + s * y)) * d0, 0.7 * c, (384 + 0.7 * (c * y - s * width / 2.0)) * d0,
                       0.7 * s, d0, d1, 0.8, 0, width};
      if (simd)
        sampleTexturePixels(tex, line, {depth.data(), image.data()});
      else
        sampleTexturePixelsScalar(tex, line, {depth.data(), image.data()});
      benchmark::DoNotOptimize(image.data());
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(width) * height);
  if (simd) state.SetLabel(activeTarget());
}

std::string sizeName(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

const bool registered = [] {
  const int sizes[][2] = {{320, 240}, {640, 480}};
  for (bool simd : {false, true}) {
    const std::string impl = simd ? "simd" : "scalar";
    for (const auto& size : sizes)
      for (int bins : {16, 32})
        for (JacobianForm form : {JacobianForm::spline, JacobianForm::kernel}) {
          const std::string name = "kernel/histogram/impl:" + impl + "/size:" + sizeName(size[0], size[1]) +
                                   "/grid:5/bins:" + std::to_string(bins) +
                                   "/form:" + (form == JacobianForm::spline ? "spline" : "kernel");
          benchmark::RegisterBenchmark(name.c_str(), histogramBench, simd, size[0], size[1], 5, bins, form)
              ->Unit(benchmark::kMicrosecond);
        }
    for (const auto& size : sizes)
      for (const auto& [kind, kind_name] : {std::pair{PhotometricKind::plain, "photometric"},
                                            std::pair{PhotometricKind::robust, "photometric_robust"},
                                            std::pair{PhotometricKind::checked, "photometric_robust_checked"},
                                            std::pair{PhotometricKind::error_histogram, "photometric_error_histogram"},
                                            std::pair{PhotometricKind::scale_counts, "photometric_scale_counts"}})
        for (GradientFilter filter : {GradientFilter::central, GradientFilter::visp7}) {
          // Central differences keep the names of earlier runs; ViSP's
          // filter (the library's default) is named.
          const std::string name = std::string("kernel/") + kind_name + "/impl:" + impl + "/size:" +
                                   sizeName(size[0], size[1]) +
                                   (filter == GradientFilter::visp7 ? "/gradient:visp7" : "");
          benchmark::RegisterBenchmark(name.c_str(), photometricBench, simd, size[0], size[1], kind, filter)
              ->Unit(benchmark::kMicrosecond);
        }
    for (const auto& size : sizes)
      for (bool rotated : {false, true}) {
        const std::string name = "kernel/texture_sampling/impl:" + impl + "/size:" + sizeName(size[0], size[1]) +
                                 "/view:" + (rotated ? "rotated" : "magnified");
        benchmark::RegisterBenchmark(name.c_str(), textureSamplingBench, simd, size[0], size[1], rotated)
            ->Unit(benchmark::kMicrosecond);
      }
  }
  return true;
}();

}  // namespace
}  // namespace histvs::kernels
