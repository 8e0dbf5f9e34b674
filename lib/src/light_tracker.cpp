#include "light_tracker.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "rank_median.hpp"

namespace histvs::detail {

namespace {

// The grid of cells. 8 x 6 cells of a 320 x 240 image are 40 px squares: a
// frame's motion (a few pixels) changes little of what each sees.
constexpr int kCellsU = 8, kCellsV = 6;
// The quantiles of each cell that the fit compares; a monotone change of
// the grey levels moves each to its image, whatever the cell holds.
constexpr std::array<double, 5> kQuantiles{0.1, 0.25, 0.5, 0.75, 0.9};
// A quantile this close to a clipped tail is left out.
constexpr double kTailMargin = 0.02;
// A law that moves mid-grey by less than this anywhere in the image, and
// the gain by less than kMinGainChange, is the fit's noise under motion:
// accepting it would let the map drift by a random walk.
constexpr double kMinShift = 2.5, kMinGainChange = 0.03;
constexpr double kTukey = 4.685;
// How many times better than no change a law must explain the cells.
constexpr double kExplained = 3;

double median(std::vector<double> v) { return detail::rankMedian(v); }

double cellU(int cu) { return (2.0 * cu + 1) / kCellsU - 1; }
double cellV(int cv) { return (2.0 * cv + 1) / kCellsV - 1; }

}  // namespace

LightMap LightMap::after(const LightMap& first) const {
  // gain (first.gain g + first.offset + first.slope_u u + first.slope_v v) + offset + slope_u u + slope_v v
  return {gain * first.gain, gain * first.offset + offset, gain * first.slope_u + slope_u,
          gain * first.slope_v + slope_v};
}

void LightTracker::reset() {
  have_previous_ = changed_ = false;
  map_ = LightMap{};
}

LightTracker::Cells LightTracker::cells(const std::uint8_t* image, int w, int h) {
  constexpr std::size_t n = kCellsU * kCellsV;
  histogram_.assign(n, std::array<int, 256>{});
  if (column_.size() != static_cast<std::size_t>(w)) {
    column_.resize(static_cast<std::size_t>(w));
    for (int x = 0; x < w; ++x) column_[static_cast<std::size_t>(x)] = x * kCellsU / w;
  }
  for (int y = 0; y < h; ++y) {
    std::array<int, 256>* cells_of_row = histogram_.data() + static_cast<std::ptrdiff_t>(y * kCellsV / h) * kCellsU;
    const std::uint8_t* row = image + static_cast<std::ptrdiff_t>(y) * w;
    for (int x = 0; x < w; ++x) ++cells_of_row[column_[static_cast<std::size_t>(x)]][row[x]];
  }
  Cells c;
  c.quantile.assign(n * kQuantiles.size(), -1);
  for (std::size_t k = 0; k < n; ++k) {
    const std::array<int, 256>& hk = histogram_[k];
    long total = 0;
    for (int count : hk) total += count;
    if (total == 0) continue;
    // A quantile inside a clipped tail (pixels at 0 or 255) says nothing of
    // the law; it stays -1, unusable.
    const double low = static_cast<double>(hk[0]) / total, high = static_cast<double>(hk[255]) / total;
    long below = 0;
    int g = 0;
    for (std::size_t q = 0; q < kQuantiles.size(); ++q) {
      const double p = kQuantiles[q];
      if (p <= low + kTailMargin || p >= 1 - high - kTailMargin) continue;
      // The grey level of rank p, interpolated within its level.
      while (g < 255 && static_cast<double>(below + hk[static_cast<std::size_t>(g)]) < p * total)
        below += hk[static_cast<std::size_t>(g++)];
      const double inside =
          hk[static_cast<std::size_t>(g)] > 0 ? (p * total - below) / hk[static_cast<std::size_t>(g)] : 0.5;
      c.quantile[k * kQuantiles.size() + q] = g - 0.5 + std::clamp(inside, 0.0, 1.0);
    }
  }
  return c;
}

bool LightTracker::fit(const Cells& from, const Cells& to, LightMap& law) {
  struct Row {
    double x, u, v, y;  // y = gain x + offset + u slope_u + v slope_v
  };
  std::vector<Row> rows;
  std::size_t usable = 0;
  for (int cv = 0; cv < kCellsV; ++cv)
    for (int cu = 0; cu < kCellsU; ++cu) {
      const auto k = static_cast<std::size_t>(cv * kCellsU + cu);
      bool any = false;
      for (std::size_t q = 0; q < kQuantiles.size(); ++q) {
        const double x = from.quantile[k * kQuantiles.size() + q], y = to.quantile[k * kQuantiles.size() + q];
        if (x < 0 || y < 0) continue;
        rows.push_back({x, cellU(cu), cellV(cv), y});
        any = true;
      }
      usable += any;
    }
  // Four unknowns, and enough of the grid to outvote a shadow.
  if (usable < kCellsU * kCellsV / 4) return false;
  // The start: a line through the medians of the two frames' quantiles, its
  // gain from their spreads about them.
  Eigen::Vector4d p(1, 0, 0, 0);
  {
    std::vector<double> xs, ys;
    for (const Row& r : rows) {
      xs.push_back(r.x);
      ys.push_back(r.y);
    }
    const double mx = median(xs), my = median(ys);
    std::vector<double> dx, dy;
    for (const Row& r : rows) {
      dx.push_back(std::abs(r.x - mx));
      dy.push_back(std::abs(r.y - my));
    }
    const double sx = median(dx), sy = median(dy);
    p[0] = sx > 0 ? sy / sx : 1;
    p[1] = my - p[0] * mx;
  }
  std::vector<double> residual(rows.size()), magnitude(rows.size());
  for (int iteration = 0; iteration < 10; ++iteration) {
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const Row& r = rows[i];
      residual[i] = r.y - (p[0] * r.x + p[1] + p[2] * r.u + p[3] * r.v);
      magnitude[i] = std::abs(residual[i]);
    }
    // 1.4826 MAD estimates a normal spread; half a grey level is the cells'
    // own noise under a frame's motion.
    const double scale = kTukey * std::max(1.4826 * median(magnitude), 0.5);
    Eigen::Matrix4d a = Eigen::Matrix4d::Zero();
    Eigen::Vector4d b = Eigen::Vector4d::Zero();
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const double t = residual[i] / scale;
      if (std::abs(t) >= 1) continue;
      const double w = (1 - t * t) * (1 - t * t);
      const Row& r = rows[i];
      const Eigen::Vector4d j(r.x, 1, r.u, r.v);
      a += w * j * j.transpose();
      b += w * j * r.y;
    }
    const Eigen::LDLT<Eigen::Matrix4d> ldlt(a);
    if (ldlt.info() != Eigen::Success || !(ldlt.rcond() > 1e-12)) return false;
    p = ldlt.solve(b);
  }
  if (!p.allFinite() || p[0] <= 0.2 || p[0] >= 5) return false;
  law = {p[0], p[1], p[2], p[3]};
  // A change of light is a law that explains the cells far better than no
  // change: the camera's own motion changes the cells too, but no affine
  // law of the grey levels explains that.
  std::vector<double> unchanged(rows.size()), fitted(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const Row& r = rows[i];
    unchanged[i] = std::abs(r.y - r.x);
    fitted[i] = std::abs(r.y - law.at(r.x, r.u, r.v));
  }
  return median(unchanged) > kExplained * median(fitted) + 0.5;
}

void LightTracker::observe(const std::uint8_t* image, int w, int h) {
  Cells now = cells(image, w, h);
  if (have_previous_) {
    LightMap step;
    if (fit(now, previous_, step)) {
      double shift = 0;
      for (double u : {-1.0, 1.0})
        for (double v : {-1.0, 1.0}) shift = std::max(shift, std::abs(step.at(128, u, v) - 128));
      if (shift > kMinShift || std::abs(step.gain - 1) > kMinGainChange) {
        map_ = map_.after(step);
        changed_ = true;
      }
    }
  }
  previous_ = std::move(now);
  have_previous_ = true;
}

}  // namespace histvs::detail
