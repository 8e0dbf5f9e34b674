// histogramPass (vectorised) against histogramPassScalar, on every compiled
// target the CPU runs.
//
// Criterion: for every window k, bin i and column c,
//   |simd[k][i][c] - scalar[k][i][c]| <= 1e-5 * max(M[k][c], T[k][c])
// with M[k][c] = max_j |scalar[k][j][c]|, the largest magnitude in that
// column of that window's table, and T[k][c] = sqrt(sum_x t_c(x)^2), the
// root sum of squares of the per-pixel terms t_c(x) that the column adds up
// over the window's pixels x (for the f-weighted columns B and E, of the
// unweighted terms of A and D, which bound them as 0 <= f <= 1). T matters
// only where the terms cancel far below their own size (a bin holding the
// whole window, where the gradients of a hard cell telescope; the kernel
// form, whose columns sum to nearly zero over the bins, docs/derivation.md
// [kernel-moments]): there no float computation of the terms can meet 1e-5
// of M. T is itself computed by histogramPassScalar, on one single-pixel
// window per pixel. Images of one grey level are held to another bound
// (OneLevelImagesStayAccurate).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <sstream>
#include <vector>

#include "histvs_kernels/histogram_pass.hpp"
#include "histvs_kernels/simd.hpp"
#include "kernel_test_support.hpp"

namespace histvs::kernels::test {
namespace {

constexpr double kTolerance = 1e-5;

struct Case {
  int width = 320, height = 240;
  Texture texture = Texture::random;
  int cells = 5;
  WindowKind kind = WindowKind::hard;
  int bins = 32;
  JacobianForm form = JacobianForm::spline;
  GradientFilter gradient = GradientFilter::central;
  bool depth_map = false;
  int extra_border = 0;  // beyond the filter's reach
  // When set, these windows replace the cells x cells grid (they must keep
  // the filter's reach inside the image).
  const std::vector<Window>* windows = nullptr;
  double tolerance = kTolerance;
  bool l1_terms = false;  // T as the sum of |t_c(x)| (OneLevelImagesStayAccurate)
};

std::string describe(const Case& c) {
  std::ostringstream s;
  s << c.width << "x" << c.height
    << (c.texture == Texture::random ? " random" : c.texture == Texture::smooth ? " smooth" : " flat") << " " << c.cells << "x"
    << c.cells << " " << name(c.kind) << " bins=" << c.bins
    << (c.form == JacobianForm::spline ? " spline" : " kernel") << " filter=" << static_cast<int>(c.gradient)
    << (c.depth_map ? " depth-map" : " constant-Z") << " border+" << c.extra_border;
  return s.str();
}

// T[k][c] of the criterion above, window-major; with `l1`, sum_x |t_c(x)|
// instead of the root sum of squares.
std::vector<double> termNorms(const HistogramPassInput& in, bool l1) {
  const int cols = tableColumns(in.form);
  std::vector<double> norms(static_cast<std::size_t>(in.window_count) * cols, 0.0);
  HistogramPassInput single = in;
  single.bins = 2;  // every pixel in bin 0: its table row is its terms
  constexpr std::size_t kChunk = 4096;
  std::vector<Window> pixels;
  std::vector<double> rows;
  for (int k = 0; k < in.window_count; ++k) {
    const Window& w = in.windows[k];
    double* norm = norms.data() + static_cast<std::size_t>(k) * cols;
    auto flush = [&] {
      single.windows = pixels.data();
      single.window_count = static_cast<int>(pixels.size());
      rows.resize(tableSize(single));
      histogramPassScalar(single, rows.data());
      for (std::size_t p = 0; p < pixels.size(); ++p)
        for (int col = 0; col < cols; ++col) {
          const int source = col == 1 ? 0 : col >= 8 ? col - 6 : col;
          const double t = rows[p * 2 * cols + source];
          norm[col] += l1 ? std::abs(t) : t * t;
        }
      pixels.clear();
    };
    for (int v = w.v_begin; v < w.v_end; ++v)
      for (int u = w.u_begin; u < w.u_end; ++u) {
        const int du = u - w.u_begin, dv = v - w.v_begin;
        pixels.push_back({u, u + 1, v, v + 1, w.wu + du, w.wv + dv, w.dwu + du, w.dwv + dv});
        if (pixels.size() == kChunk) flush();
      }
    if (!pixels.empty()) flush();
    if (!l1)
      for (int col = 0; col < cols; ++col) norm[col] = std::sqrt(norm[col]);
  }
  return norms;
}

// A pass over `windows` of `img`, with the depth map when one is given, else
// at constant depth z.
HistogramPassInput passInput(const TestImage& img, const TestDepth* depth, double z, JacobianForm form, int bins,
                             const std::vector<Window>& windows) {
  HistogramPassInput in;
  in.image = img.view();
  in.depth = depth ? depth->view() : Depth{nullptr, 0, z};
  in.camera = cameraFor(img.width, img.height);
  in.form = form;
  in.bins = bins;
  in.windows = windows.data();
  in.window_count = static_cast<int>(windows.size());
  return in;
}

void expectMatchesScalar(const Case& c) {
  SCOPED_TRACE(describe(c));
  const TestImage img = makeImage(c.width, c.height, c.texture, static_cast<std::uint32_t>(c.bins + c.cells));
  const TestDepth depth = makeDepth(c.width, c.height, 11);
  const int border = gradientRadius(c.gradient) + c.extra_border;
  const WindowGrid grid = makeGrid(c.width, c.height, border, c.cells, c.kind);
  const std::vector<Window>& windows = c.windows ? *c.windows : grid.windows;

  HistogramPassInput in = passInput(img, c.depth_map ? &depth : nullptr, 1.7, c.form, c.bins, windows);
  in.gradient = c.gradient;

  std::vector<double> expected(tableSize(in)), actual(tableSize(in), -1.0);
  histogramPassScalar(in, expected.data());
  // One float past an aligned start: the pass must not assume alignment.
  std::vector<float> scratch(histogramScratchFloats(in) + 1);
  histogramPass(in, actual.data(), scratch.data() + 1);

  const int cols = tableColumns(c.form);
  const std::vector<double> norms = termNorms(in, c.l1_terms);
  int failures = 0;
  for (int k = 0; k < in.window_count; ++k) {
    const double* e = expected.data() + static_cast<std::size_t>(k) * c.bins * cols;
    const double* a = actual.data() + static_cast<std::size_t>(k) * c.bins * cols;
    for (int col = 0; col < cols; ++col) {
      double scale = 0;
      for (int i = 0; i < c.bins; ++i) scale = std::max(scale, std::abs(e[i * cols + col]));
      scale = std::max(scale, norms[static_cast<std::size_t>(k) * cols + col]);
      for (int i = 0; i < c.bins; ++i) {
        const double diff = std::abs(a[i * cols + col] - e[i * cols + col]);
        if (diff > c.tolerance * scale && ++failures <= 5)
          ADD_FAILURE() << "window " << k << " bin " << i << " column " << col << ": simd " << a[i * cols + col]
                        << " scalar " << e[i * cols + col] << " scale " << scale;
      }
    }
  }
  EXPECT_EQ(failures, 0);
}

class HistogramSimd : public PerTarget {};

constexpr GradientFilter kFilters[] = {GradientFilter::central, GradientFilter::sobel, GradientFilter::visp7};
constexpr int kBins[] = {2, 3, 16, 32, 64, 255, 256};

// Window layouts 1x1 .. 9x9 of every kind, both forms, on sizes that are not
// multiples of any vector width; bins, filter, depth, texture and border
// cycle so that each value meets each layout several times.
TEST_P(HistogramSimd, LayoutsMatchScalar) {
  const int sizes[][2] = {{37, 29}, {321, 241}, {320, 240}};
  const int cells[] = {1, 2, 3, 5, 9};
  int n = 0;
  for (const auto& size : sizes)
    for (int g : cells)
      for (WindowKind kind : {WindowKind::hard, WindowKind::gaussian, WindowKind::cos2})
        for (JacobianForm form : {JacobianForm::spline, JacobianForm::kernel}) {
          Case c;
          c.width = size[0];
          c.height = size[1];
          c.cells = g;
          c.kind = kind;
          c.form = form;
          c.bins = kBins[n % 7];
          c.gradient = kFilters[n % 3];
          c.depth_map = n % 4 >= 2;
          c.texture = n % 5 < 3 ? Texture::random : Texture::smooth;
          c.extra_border = (n / 2) % 3 == 0 ? 0 : (n / 2) % 3 == 1 ? 1 : 4;
          ++n;
          expectMatchesScalar(c);
        }
}

// Every bin count, including those whose bin edges fall on 8-bit levels
// (16, 256: the knots of docs/derivation.md [floor-convention]).
TEST_P(HistogramSimd, AllBinCountsMatchScalar) {
  for (int bins : kBins)
    for (JacobianForm form : {JacobianForm::spline, JacobianForm::kernel})
      for (Texture texture : {Texture::random, Texture::smooth}) {
        Case c;
        c.bins = bins;
        c.form = form;
        c.texture = texture;
        c.kind = form == JacobianForm::spline ? WindowKind::hard : WindowKind::cos2;
        expectMatchesScalar(c);
      }
}

// Every filter with constant and per-pixel depth, both forms and textures.
TEST_P(HistogramSimd, FiltersAndDepthMatchScalar) {
  for (GradientFilter f : kFilters)
    for (bool depth_map : {false, true})
      for (JacobianForm form : {JacobianForm::spline, JacobianForm::kernel})
        for (Texture texture : {Texture::random, Texture::smooth}) {
          Case c;
          c.width = 321;
          c.height = 241;
          c.cells = 3;
          c.kind = WindowKind::gaussian;
          c.gradient = f;
          c.depth_map = depth_map;
          c.form = form;
          c.texture = texture;
          c.extra_border = 3;
          expectMatchesScalar(c);
        }
}

// Windows wide enough for several flushes of the float accumulators.
TEST_P(HistogramSimd, LargeWindowsStayAccurate) {
  for (JacobianForm form : {JacobianForm::spline, JacobianForm::kernel})
    for (Texture texture : {Texture::random, Texture::smooth}) {
      Case c;
      c.width = 640;
      c.height = 480;
      c.cells = 1;
      c.kind = form == JacobianForm::spline ? WindowKind::hard : WindowKind::cos2;
      c.form = form;
      c.texture = texture;
      c.bins = 16;
      expectMatchesScalar(c);
    }
}

// gx x gy grids (1 x N, N x 1, ...) of every kind, and windows 1 to 9
// pixels wide or tall starting on even and odd columns and rows: the kernel
// form's constant-Z path walks columns in pairs, so both parities of
// u_begin and of u_end must be met, and windows narrower than a vector.
TEST_P(HistogramSimd, UnevenGridsAndNarrowWindowsMatchScalar) {
  const int grids[][2] = {{1, 5}, {5, 1}, {1, 9}, {9, 1}, {2, 7}, {7, 3}};
  int n = 0;
  for (const auto& g : grids)
    for (WindowKind kind : {WindowKind::hard, WindowKind::cos2})
      for (JacobianForm form : {JacobianForm::spline, JacobianForm::kernel})
        for (bool depth_map : {false, true}) {
          Case c;
          c.width = n % 2 ? 321 : 64;
          c.height = n % 2 ? 49 : 241;
          c.kind = kind;
          c.form = form;
          c.depth_map = depth_map;
          c.bins = kBins[n % 7];
          c.texture = n % 3 ? Texture::random : Texture::smooth;
          const int border = gradientRadius(c.gradient);
          const std::vector<Axis> us = makeAxes(c.width, border, g[0], kind), vs = makeAxes(c.height, border, g[1], kind);
          std::vector<Window> windows;
          for (const Axis& av : vs)
            for (const Axis& au : us)
              windows.push_back({au.begin, au.end, av.begin, av.end, au.w.data(), av.w.data(), au.dw.data(), av.dw.data()});
          c.windows = &windows;
          ++n;
          expectMatchesScalar(c);
        }
  // Narrow windows: w x h pixels at (u, v), cut out of one cos^2 axis pair
  // (weights need not vanish at the border for this comparison).
  const std::vector<Axis> us = makeAxes(96, 1, 1, WindowKind::cos2), vs = makeAxes(40, 1, 1, WindowKind::cos2);
  for (JacobianForm form : {JacobianForm::spline, JacobianForm::kernel})
    for (bool depth_map : {false, true}) {
      std::vector<Window> windows;
      for (int w = 1; w <= 9; ++w)
        for (int start : {10, 11}) {
          const int u = start + 3 * w, v = 2 + w;
          const int du = u - us[0].begin, dv = v - vs[0].begin;
          windows.push_back({u, u + w, v, v + 9, us[0].w.data() + du, vs[0].w.data() + dv, us[0].dw.data() + du,
                             vs[0].dw.data() + dv});
          windows.push_back({u, u + 9, v, v + w, us[0].w.data() + du, vs[0].w.data() + dv, us[0].dw.data() + du,
                             vs[0].dw.data() + dv});
        }
      Case c;
      c.width = 96;
      c.height = 40;
      c.form = form;
      c.depth_map = depth_map;
      c.windows = &windows;
      expectMatchesScalar(c);
    }
}

// The library calls the pass once per grid row of windows (HistogramGrid):
// a window's table must not depend on which other windows share its call,
// bit for bit, nor on repeating the call with the same scratch.
TEST_P(HistogramSimd, WindowResultsIndependentOfCallGrouping) {
  for (JacobianForm form : {JacobianForm::spline, JacobianForm::kernel})
    for (bool depth_map : {false, true}) {
      SCOPED_TRACE(std::string(form == JacobianForm::spline ? "spline" : "kernel") +
                   (depth_map ? " depth-map" : " constant-Z"));
      constexpr int kCells = 5;
      const TestImage img = makeImage(321, 241, Texture::random, 7);
      const TestDepth depth = makeDepth(321, 241, 5);
      const WindowGrid grid = makeGrid(321, 241, 1, kCells, WindowKind::cos2);
      const HistogramPassInput in = passInput(img, depth_map ? &depth : nullptr, 1.3, form, 32, grid.windows);
      std::vector<double> whole(tableSize(in)), again(tableSize(in), -1.0);
      std::vector<float> scratch(histogramScratchFloats(in));
      histogramPass(in, whole.data(), scratch.data());
      histogramPass(in, again.data(), scratch.data());
      EXPECT_EQ(again, whole);

      std::vector<double> rows(tableSize(in), -1.0);
      HistogramPassInput part = in;
      part.window_count = kCells;
      const std::size_t per_row = tableSize(part);
      for (int r = kCells - 1; r >= 0; --r) {  // reversed, to change what precedes each call
        part.windows = grid.windows.data() + r * kCells;
        histogramPass(part, rows.data() + r * per_row, scratch.data());
      }
      EXPECT_EQ(rows, whole);
    }
}

// Windows of one column of a grid that a chained walk (the kernel form at
// constant Z) must share out: three and four overlapping at once, gaps,
// ends and starts inside one 16-row band, identical windows, windows taller
// than a float accumulator may grow before it is flushed, and windows of
// other columns interleaved in the list.
TEST_P(HistogramSimd, ArbitraryOverlapsInOneColumnMatchScalar) {
  const int width = 97, height = 700;
  const std::vector<Axis> us = makeAxes(width, 1, 3, WindowKind::cos2), vs = makeAxes(height, 1, 1, WindowKind::cos2);
  const Axis& v = vs[0];
  const int rows[][2] = {{1, 40},    {5, 23},   {17, 18},  {20, 60},  {20, 60}, {23, 90},  {40, 41},
                         {61, 79},   {80, 96},  {96, 113}, {100, 101}, {150, 698}, {1, 698}, {300, 330},
                         {330, 346}, {346, 360}};
  std::vector<Window> windows;
  int n = 0;
  for (const auto& r : rows) {
    const Axis& u = us[n++ % 2 == 0 ? 1 : n % 3 == 0 ? 0 : 2];
    const int dv = r[0] - v.begin;
    windows.push_back({u.begin, u.end, r[0], r[1], u.w.data(), v.w.data() + dv, u.dw.data(), v.dw.data() + dv});
  }
  for (JacobianForm form : {JacobianForm::kernel, JacobianForm::spline})
    for (bool depth_map : {false, true}) {
      Case c;
      c.width = width;
      c.height = height;
      c.form = form;
      c.depth_map = depth_map;
      c.bins = 16;
      c.texture = Texture::smooth;
      c.windows = &windows;
      expectMatchesScalar(c);
    }
}

// One grey level everywhere: every pixel of a window adds to the same table
// row, the worst case for the float accumulators. Between two moves into
// double one accumulator then sums thousands of terms, whose roundings need
// not cancel: a float sum of n terms is only held to about n 2^-24 of the
// sum of their magnitudes. So here T is sum_x |t_c(x)| and the tolerance
// 1e-4 (several thousand additions).
TEST_P(HistogramSimd, OneLevelImagesStayAccurate) {
  for (JacobianForm form : {JacobianForm::kernel, JacobianForm::spline})
    for (WindowKind kind : {WindowKind::hard, WindowKind::gaussian, WindowKind::cos2})
      for (int cells : {1, 2}) {
        Case c;
        c.width = 401;
        c.height = 333;
        c.texture = Texture::flat;
        c.cells = cells;
        c.kind = kind;
        c.form = form;
        c.bins = 16;
        c.tolerance = 1e-4;
        c.l1_terms = true;
        expectMatchesScalar(c);
      }
}

// The threads of HistogramGrid run parts of one call: every part count
// fills the same table bit for bit, and a part writes only its windows' rows.
// With a join buffer, the kernel form at constant depth may also cut a
// window at its split row between two parts, which write no row of it;
// histogramPassJoin then writes exactly those. On 3 x 3 cos2 windows
// (about 160 x 120 pixels, split) 2 or 4 parts must cut some; on 5 x 5
// (about 107 x 79, walked whole) none is cut.
TEST_P(HistogramSimd, PartsFillTheSameTableBitForBit) {
  for (JacobianForm form : {JacobianForm::kernel, JacobianForm::spline})
    for (WindowKind kind : {WindowKind::cos2, WindowKind::gaussian})
      for (int cells : {3, 5})
        for (bool depth_map : {false, true})
          for (Texture texture : {Texture::random, Texture::smooth, Texture::flat}) {
            SCOPED_TRACE(std::string(form == JacobianForm::spline ? "spline " : "kernel ") + name(kind) + " " +
                         std::to_string(cells) + (depth_map ? " depth-map" : " constant-Z") +
                         (texture == Texture::random   ? " random"
                          : texture == Texture::smooth ? " smooth"
                                                       : " flat"));
            const TestImage img = makeImage(323, 239, texture, 9);
            const TestDepth depth = makeDepth(323, 239, 4);
            const WindowGrid grid = makeGrid(323, 239, 3, cells, kind);
            const HistogramPassInput in = passInput(img, depth_map ? &depth : nullptr, 0.8, form, 16, grid.windows);
            std::vector<float> scratch(histogramScratchFloats(in));
            std::vector<double> whole(tableSize(in));
            EXPECT_EQ(histogramPass(in, whole.data(), scratch.data()), static_cast<int>(grid.windows.size()))
                << "one part ends every window";
            const std::size_t per_window = tableSize(in) / grid.windows.size();
            const bool splits = form == JacobianForm::kernel && kind == WindowKind::cos2 && !depth_map && cells == 3;
            for (bool with_join : {false, true})
              for (int parts : {2, 3, 4, 7, 25, 40}) {
                SCOPED_TRACE(std::to_string(parts) + " parts" + (with_join ? " with join" : ""));
                std::vector<double> join(with_join ? histogramJoinDoubles(in, parts) : 0);
                // Three columns of windows, in 2 or 4 parts of equal cost: no
                // part may end where a column does.
                if (with_join && (parts == 2 || parts == 4)) {
                  EXPECT_EQ(join.empty(), !splits);
                }
                std::vector<double> table(tableSize(in), std::nan(""));
                std::vector<int> owner(grid.windows.size(), -1);
                auto row = [&](const std::vector<double>& t, std::size_t k) {
                  return std::vector<double>(t.begin() + static_cast<std::ptrdiff_t>(k * per_window),
                                             t.begin() + static_cast<std::ptrdiff_t>((k + 1) * per_window));
                };
                auto same = [](const std::vector<double>& x, const std::vector<double>& y) {
                  for (std::size_t i = 0; i < x.size(); ++i)
                    if (!(x[i] == y[i] || (std::isnan(x[i]) && std::isnan(y[i])))) return false;
                  return true;
                };
                for (int p = parts - 1; p >= 0; --p) {
                  const std::vector<double> before = table;
                  std::vector<int> ended(grid.windows.size(), -1);
                  const int count = histogramPass(in, table.data(), scratch.data(), p, parts,
                                                  join.empty() ? nullptr : join.data(), ended.data());
                  std::vector<int> wrote;
                  for (std::size_t k = 0; k < grid.windows.size(); ++k) {
                    const std::vector<double> was = row(before, k), now = row(table, k);
                    if (std::isnan(was[0]) && !std::isnan(now[0])) {
                      owner[k] = p;
                      wrote.push_back(static_cast<int>(k));
                    } else {
                      EXPECT_TRUE(same(was, now)) << "part " << p << " wrote window " << k;
                    }
                  }
                  // The windows a part says it ended are the ones it wrote.
                  ended.resize(static_cast<std::size_t>(std::max(count, 0)));
                  std::sort(ended.begin(), ended.end());
                  EXPECT_EQ(ended, wrote) << "part " << p;
                }
                const std::size_t cut = static_cast<std::size_t>(std::count(owner.begin(), owner.end(), -1));
                EXPECT_EQ(cut * 2 * per_window, join.size()) << "the windows no part wrote are the cut ones";
                const std::vector<double> parted = table;
                histogramPassJoin(in, table.data(), join.empty() ? nullptr : join.data(), parts);
                for (std::size_t k = 0; k < grid.windows.size(); ++k) {
                  if (owner[k] < 0) continue;
                  EXPECT_TRUE(same(row(parted, k), row(table, k))) << "the join wrote window " << k;
                }
                EXPECT_EQ(table, whole);
              }
          }
}

TEST_P(HistogramSimd, FloatImageFallsBackToScalar) {
  const TestImage img = makeImage(37, 29, Texture::smooth, 3);
  std::vector<double> intensities(img.pixels.size());
  for (std::size_t i = 0; i < intensities.size(); ++i) intensities[i] = img.pixels[i] + 0.25;
  const WindowGrid grid = makeGrid(37, 29, 1, 2, WindowKind::cos2);
  HistogramPassInput in = passInput(img, nullptr, 1.0, JacobianForm::kernel, 16, grid.windows);
  in.float_image = intensities.data();
  std::vector<double> expected(tableSize(in)), actual(tableSize(in));
  histogramPassScalar(in, expected.data());
  std::vector<float> scratch(histogramScratchFloats(in));
  histogramPass(in, actual.data(), scratch.data());
  EXPECT_EQ(actual, expected);
}

INSTANTIATE_TEST_SUITE_P(Targets, HistogramSimd, ::testing::ValuesIn(compiledTargets()), targetName);

TEST(SimdTargets, ListsCompiledTargetsAndDispatchesToEach) {
  const std::vector<SimdTarget> targets = compiledTargets();
  ASSERT_FALSE(targets.empty());
  std::ostringstream report;
  for (const SimdTarget& t : targets) {
    report << " " << t.name << (t.cpu_supported ? "" : " (skipped: not supported by this CPU)");
    if (!t.cpu_supported) {
      EXPECT_FALSE(forceTarget(t.id));
      continue;
    }
    ASSERT_TRUE(forceTarget(t.id));
    EXPECT_EQ(activeTarget(), t.name);
  }
  resetTarget();
  const auto best = std::find_if(targets.begin(), targets.end(), [](const SimdTarget& t) { return t.cpu_supported; });
  ASSERT_NE(best, targets.end());
  EXPECT_EQ(activeTarget(), best->name);
  std::cout << "[ targets  ] compiled:" << report.str() << "; dispatching to " << activeTarget() << "\n";
}

}  // namespace
}  // namespace histvs::kernels::test
