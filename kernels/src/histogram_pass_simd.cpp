// Vectorised histogram pass (docs/derivation.md [one-pass-moments],
// [spline-form], [kernel-moments]), compiled once per Highway target by
// foreach_target.h, plus the target control of simd.hpp.
//
// Every pixel of a window adds one row of 8 floats (w and the six Jacobian
// moments, then an unused lane) to the row of its 8-bit level in that
// window's float level table. Indexing by level rather than by bin keeps
// bin, fraction and their double rounding out of the scatter: the float
// tables are flushed into a double level table, and each level's (i0, f) is
// applied once per window, in double, when the window is finished.
//
// The kernel form at constant Z (the default path) is separable: a pixel's
// row is F1(u) W1(v) + F2(u) W2(v), lane-wise (ChainPass). Windows that share
// their columns (a column of a window grid) are walked together: bands of
// kBandRows image rows, and in each band blocks of a few columns whose F1, F2
// stay in registers while the block's rows go by, each pixel read once and
// added to every window of the column that holds it. A pixel then costs its
// level load and one table add per window. The other paths (spline form,
// depth maps) compute each window on its own: vectors of pixels give the 8
// quantities, a transpose makes them rows.
//
// A window's result depends on nothing but that window: its pixels are added
// in an order set by its own rectangle (and split row) and the fixed band
// grid, to the table copy of their column's parity, in the same float
// operations whichever other windows share the walk, and its float rows are
// flushed on a schedule set by its own size. Hence calls may group windows in
// any way, and the thread count (which sets the parts, histogramPass) cannot
// change a bit. A large window split in two halves (ChainPass) lets two parts
// share a column of windows without walking any row twice.
#include "histvs_kernels/simd.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>

#ifndef HISTVS_KERNELS_HISTOGRAM_PASS_SIMD_SHARED_
#define HISTVS_KERNELS_HISTOGRAM_PASS_SIMD_SHARED_
namespace histvs::kernels::histogram_simd {

constexpr int kLevels = 256;
constexpr int kRowFloats = 8;  // one window's row: w, 6 moments, 1 unused lane
// One copy of one window's float level table.
constexpr std::size_t kLevelFloats = static_cast<std::size_t>(kLevels) * kRowFloats;
// Interleaved copies of a window's level table, chosen by column: pixels
// added one after the other, which in smooth images share a level, go to
// different copies, so a row add need not wait for the previous one's store
// (docs/cost-model.md, "Default histogram pass"). Two: four measured slower,
// every copy costing its read when the window is finished, and three
// windows' tables (48 KB) then fit in L1.
constexpr int kCopies = 2;
// Tables a chained walk carries at once: the two a row can meet in a
// half-overlapping grid, and a third that starts in the band where one ends.
// (A split window's halves meet at a row where the walk's band is cut, so
// they need no more.)
constexpr int kChainSlots = 3;
constexpr std::size_t kTableFloats = static_cast<std::size_t>(kChainSlots) * kCopies * kLevelFloats;
// Image rows per band of the chained walk. Bands sit on a fixed grid of
// image rows (not of window rows), so that every window meets the same bands
// whichever windows it is walked with.
constexpr int kBandRows = 16;
static_assert(kBandRows <= 32, "a band's rows are bits of a 32-bit word (WalkBlock's flat)");
// Pixel visits of a window between flushes of its float rows into double:
// one float accumulator (two copies at least) then takes at most
// kFlushVisits / 2 additions, which keeps its rounding near 1e-6 relative.
// Windows of a 5 x 5 grid on 320 x 240 images stay under it: never flushed
// before they end.
constexpr int kFlushVisits = 8192;
constexpr int kMaxLanes = 16;  // Lanes of the widest vector any path uses
constexpr std::size_t kAlignFloats = 16;
// Per column of a chain: F1, then F2 (see ChainPass).
constexpr int kFactorFloats = 2 * kRowFloats;
// Per row of a band: W1, then W2, of each slot.
constexpr int kWeightFloats = kChainSlots * 2 * kRowFloats;
// Windows planned at once; longer lists are cut into batches of this many.
constexpr int kMaxBatch = 256;

struct Scratch {
  float* tables;   // float level tables: kCopies per slot
  double* sums;    // kChainSlots double level tables, kLevels x kRowFloats each
  float* rows;     // kMaxLanes transposed pixel rows
  float* weights;  // kBandRows x kWeightFloats
  float* factors;  // a chain's F1(u), F2(u), kFactorFloats per column
  float* wu;       // current window's wu in float, from u_begin
  float* gu;       // current window's dwu * px in float, from u_begin
};

constexpr std::size_t kSumFloats = 2 * static_cast<std::size_t>(kChainSlots) * kLevelFloats;

inline std::size_t perColumn(int width) { return static_cast<std::size_t>(std::max(width, 0)) + kMaxLanes; }

inline std::size_t scratchFloats(int width) {
  return kAlignFloats + kTableFloats + kSumFloats + kMaxLanes * kRowFloats + kBandRows * kWeightFloats +
         (2 + kFactorFloats) * perColumn(width);
}

inline Scratch carve(float* scratch, int width) {
  constexpr std::uintptr_t bytes = kAlignFloats * sizeof(float);
  const auto addr = reinterpret_cast<std::uintptr_t>(scratch);
  float* p = scratch + (((addr + bytes - 1) & ~(bytes - 1)) - addr) / sizeof(float);
  // Every block keeps the 64-byte alignment of the first.
  Scratch s;
  s.tables = p;
  s.sums = reinterpret_cast<double*>(s.tables + kTableFloats);
  s.rows = s.tables + kTableFloats + kSumFloats;
  s.weights = s.rows + kMaxLanes * kRowFloats;
  s.factors = s.weights + kBandRows * kWeightFloats;
  s.wu = s.factors + kFactorFloats * perColumn(width);
  s.gu = s.wu + perColumn(width);
  return s;
}

// Base bin and fraction of every 8-bit level, computed exactly as
// histogramPassScalar does (docs/derivation.md [floor-convention]), so that
// levels on a knot land in the same bin as in the reference.
struct Levels {
  int i0[kLevels];
  double f[kLevels];
};

inline void levelBins(int bins, Levels* lb) {
  const double scale = (bins - 1) / 255.0;
  for (int l = 0; l < kLevels; ++l) {
    const double ibar = l * scale;
    lb->i0[l] = std::clamp(static_cast<int>(std::floor(ibar)), 0, bins - 2);
    lb->f[l] = ibar - lb->i0[l];
  }
}

inline long pixelCount(const Window& w) {
  return static_cast<long>(std::max(w.u_end - w.u_begin, 0)) * std::max(w.v_end - w.v_begin, 0);
}

// Windows [first, first + n) of a call in processing order: windows with the
// same columns together (in order of first appearance), by first row within
// them. group[i] is equal for windows with the same columns.
inline void orderByColumns(const Window* windows, int first, int n, int* order, int* group) {
  int first_of[kMaxBatch];
  for (int i = 0; i < n; ++i) {
    first_of[i] = i;
    for (int j = 0; j < i; ++j)
      if (sameColumns(windows[first + i], windows[first + j])) {
        first_of[i] = first_of[j];
        break;
      }
  }
  auto before = [&](int a, int b) {
    if (first_of[a] != first_of[b]) return first_of[a] < first_of[b];
    const int va = windows[first + a].v_begin, vb = windows[first + b].v_begin;
    return va != vb ? va < vb : a < b;
  };
  for (int i = 0; i < n; ++i) {
    int j = i;
    while (j > 0 && before(i, order[j - 1])) {
      order[j] = order[j - 1];
      --j;
    }
    order[j] = i;
  }
  for (int i = 0; i < n; ++i) group[i] = first_of[order[i]];
}

// Splits `n` items of costs cost[0 .. n) into `parts` consecutive runs: they
// are filled in order up to the least cost that lets `parts` runs take every
// item (found by bisection), so that the costliest run, the one the others
// wait for, is as cheap as consecutive runs allow. part[i] is item i's run.
inline void fillParts(const long* cost, int n, int parts, int* part) {
  auto filled = [&](long most, bool keep) {
    int p = 0;
    long sum = 0;
    for (int i = 0; i < n; ++i) {
      if (sum > 0 && sum + cost[i] > most) {
        ++p;
        sum = 0;
      }
      sum += cost[i];
      if (keep) part[i] = p;
    }
    return p + 1;
  };
  long lo = 0, hi = 0;
  for (int i = 0; i < n; ++i) {
    lo = std::max(lo, cost[i]);
    hi += cost[i];
  }
  while (lo < hi) {
    const long mid = lo + (hi - lo) / 2;
    if (filled(mid, false) <= parts)
      hi = mid;
    else
      lo = mid + 1;
  }
  filled(lo, true);
}

// The windows of one batch that one part computes on their own (the spline
// form, depth maps, the reference): consecutive runs of the processing order
// of about equal pixel counts.
struct Plan {
  int count = 0;
  int index[kMaxBatch];  // into the call's windows
};

inline void plan(const Window* windows, int first, int n, int part, int parts, Plan* out) {
  int order[kMaxBatch], group[kMaxBatch], owner[kMaxBatch];
  long cost[kMaxBatch];
  orderByColumns(windows, first, n, order, group);
  for (int i = 0; i < n; ++i) cost[i] = pixelCount(windows[first + order[i]]);
  fillParts(cost, n, parts, owner);
  out->count = 0;
  for (int i = 0; i < n; ++i)
    if (owner[i] == part) out->index[out->count++] = first + order[i];
}

// Windows of at most this many pixels are walked whole, whatever their split
// row: ending a half costs as much as ending a window (0.35 us; 10% of the
// default pass at 320 x 240, measured), which larger windows pay anyway in
// the flushes they need (kFlushVisits).
constexpr long kSplitPixels = 2 * kFlushVisits;

// Whether the kernel form's chained walk sums window w's rows above and below
// its split row separately (histogram_pass.hpp, Window::v_split).
inline bool hasSplit(const Window& w) {
  return w.v_begin < w.v_split && w.v_split < w.v_end && pixelCount(w) > kSplitPixels;
}

// Whether the vectorised pass walks the windows in chains (ChainPass): the
// kernel form at constant depth, on an 8-bit image.
inline bool chainedWalk(const HistogramPassInput& in) {
  return in.form == JacobianForm::kernel && in.depth.data == nullptr && in.float_image == nullptr;
}

// Whether a part may end at row r of the windows index[first .. end): every
// one of them that spans r is split there (hasSplit), so no piece the walk
// makes of them (ChainPass) spans r.
inline bool halvesMeetAt(const Window* windows, const int* index, int first, int end, int r) {
  for (int i = first; i < end; ++i) {
    const Window& x = windows[index[i]];
    if (x.v_begin < r && r < x.v_end && !(hasSplit(x) && x.v_split == r)) return false;
  }
  return true;
}

// A part's share of one column group: rows [v_from, v_to) of the windows
// index[first .. end) of a ChainPlan.
struct Segment {
  int first = 0, end = 0, v_from = 0, v_to = 0;
};

// The chained walk's share of one part in one batch. The work is cut into
// pieces, shared out as consecutive runs of about equal cost (fillParts). In
// a column group whose windows have their split (with `halves`, when the
// parts may hand halves over), a piece is the group's rows between two rows
// where parts may meet: rows no window spans, and rows every window spanning
// has its split at. A window split between two parts is a cut window: each
// part ends its half into the window's record (two tables of the window's
// size, record[i], upper half first), and histogramPassJoin adds them. In
// other groups a piece is a window: a part walks its windows whole, and two
// parts sharing a group both walk the rows their windows share.
struct ChainPlan {
  int count = 0;             // non-empty windows of the batch
  int index[kMaxBatch];      // into the call's windows, in processing order
  int group_end[kMaxBatch];  // for each window, the end of its group in index
  int record[kMaxBatch];     // per window, its record when cut, else -1
  int cut_count = 0;         // cut windows (records) of the batch, all parts
  int cut[kMaxBatch];        // the cut windows, into the call's windows, by record
  int segment_count = 0;     // this part's
  Segment segments[kMaxBatch];
};

constexpr int kMaxAtoms = 3 * kMaxBatch;

inline void planChains(const Window* windows, int first, int n, int part, int parts, bool halves, ChainPlan* out) {
  int order[kMaxBatch], group[kMaxBatch];
  orderByColumns(windows, first, n, order, group);
  out->count = 0;
  int kept_group[kMaxBatch];
  for (int i = 0; i < n; ++i) {
    if (pixelCount(windows[first + order[i]]) == 0) continue;
    kept_group[out->count] = group[i];
    out->index[out->count++] = first + order[i];
  }
  const int m = out->count;
  const int* idx = out->index;
  for (int i = m; i-- > 0;)
    out->group_end[i] = (i + 1 < m && kept_group[i + 1] == kept_group[i]) ? out->group_end[i + 1] : i + 1;
  // The pieces, with their cost in fifths of a pixel visit: a row adding to
  // two windows costs 1.6 rows adding to one (measured), so 5 for the first
  // window holding a row and 3 for each other.
  struct Atom {
    int group, first, end, from, to;
    bool rows;  // a piece of rows (else one window)
  } atom[kMaxAtoms];
  long cost[kMaxAtoms];
  int atoms = 0;
  for (int g = 0; g < m; g = out->group_end[g]) {
    const int end = out->group_end[g];
    const long width = windows[idx[g]].u_end - windows[idx[g]].u_begin;
    bool split = false;
    for (int i = g; i < end; ++i) split = split || (halves && hasSplit(windows[idx[i]]));
    if (!split) {
      for (int i = g; i < end; ++i) {
        const Window& x = windows[idx[i]];
        const long rows = x.v_end - x.v_begin;
        const long shared = i > g ? std::clamp<long>(windows[idx[i - 1]].v_end - x.v_begin, 0, rows) : 0;
        atom[atoms] = {g, i, i + 1, x.v_begin, x.v_end, false};
        cost[atoms++] = width * (5 * rows - 2 * shared);
      }
      continue;
    }
    static_assert(3 * kMaxBatch <= kMaxAtoms);
    int rows[3 * kMaxBatch], nr = 0;
    int g_to = windows[idx[g]].v_end;
    for (int i = g; i < end; ++i) {
      const Window& x = windows[idx[i]];
      g_to = std::max(g_to, x.v_end);
      rows[nr++] = x.v_begin;
      rows[nr++] = x.v_end;
      if (hasSplit(x)) rows[nr++] = x.v_split;
    }
    std::sort(rows, rows + nr);
    nr = static_cast<int>(std::unique(rows, rows + nr) - rows);
    int from = windows[idx[g]].v_begin;
    for (int c = 0; c < nr; ++c) {
      const int r = rows[c];
      if (r <= from) continue;
      if (r < g_to && !halvesMeetAt(windows, idx, g, end, r)) continue;
      long held = 0, covered = 0;
      int reach = from;  // rows before it are counted as covered
      for (int i = g; i < end; ++i) {
        const Window& x = windows[idx[i]];
        const int lo = std::max(x.v_begin, from), hi = std::min(x.v_end, r);
        if (lo >= hi) continue;
        held += hi - lo;
        covered += std::max(0, hi - std::max(lo, reach));
        reach = std::max(reach, hi);
      }
      atom[atoms] = {g, g, end, from, r, true};
      cost[atoms++] = width * (3 * held + 2 * covered);
      from = r;
    }
  }
  int owner[kMaxAtoms];
  fillParts(cost, atoms, parts, owner);
  std::fill(out->record, out->record + m, -1);
  out->cut_count = 0;
  out->segment_count = 0;
  for (int a = 0; a < atoms; ++a) {
    const Atom& at = atom[a];
    if (at.rows && a > 0 && atom[a - 1].group == at.group && owner[a - 1] != owner[a])
      for (int i = at.first; i < at.end; ++i) {
        const Window& x = windows[idx[i]];
        if (x.v_begin < at.from && at.from < x.v_end) {
          out->record[i] = out->cut_count;
          out->cut[out->cut_count++] = idx[i];
        }
      }
    if (owner[a] != part) continue;
    Segment* last = out->segment_count > 0 ? &out->segments[out->segment_count - 1] : nullptr;
    if (last && a > 0 && owner[a - 1] == part && atom[a - 1].group == at.group) {
      last->end = std::max(last->end, at.end);
      last->v_from = std::min(last->v_from, at.from);
      last->v_to = std::max(last->v_to, at.to);
    } else {
      out->segments[out->segment_count++] = {at.first, at.end, at.from, at.to};
    }
  }
}

// What ComputeQuantities needs for one window row; float copies of the doubles.
struct RowParams {
  const std::uint8_t* image = nullptr;  // pixel (0, v)
  std::ptrdiff_t stride = 0;
  const float* depth = nullptr;  // depth at (0, v), null for constant Z
  std::ptrdiff_t depth_stride = 0;
  const float* wu = nullptr;  // Scratch::wu
  const float* gu = nullptr;  // Scratch::gu
  int u_begin = 0;
  float wv = 0, gv = 0;    // wv and dwv * py of this row
  float y = 0, iz = 0;     // normalised y; 1 / constant_z
  float kx = 0, ky = 0;    // px, py times the filter's normalisation
  float half_px = 0, half_py = 0;
  float u0 = 0, inv_px = 0;
};

}  // namespace histvs::kernels::histogram_simd
#endif  // HISTVS_KERNELS_HISTOGRAM_PASS_SIMD_SHARED_

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "histogram_pass_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "chained_walk-inl.h"
#include "simd_common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace histvs::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using namespace histvs::kernels::histogram_simd;

static_assert(hn::MaxLanes(RowTag()) <= kMaxLanes);

// The 8 quantities of pixels u .. u + Lanes(d) of the row, one vector each:
// w, then w L_I (spline, docs/derivation.md [spline-form]) or c(x) (kernel,
// [kernel-weight]), then an unused zero.
template <JacobianForm kForm, GradientFilter kFilter, bool kDepthMap, class D>
HWY_INLINE void ComputeQuantities(D d, const RowParams& r, int u, hn::Vec<D> (&p)[8]) {
  using V = hn::Vec<D>;
  const V x = hn::Mul(hn::Iota(d, static_cast<float>(u) - r.u0), hn::Set(d, r.inv_px));
  const V y = hn::Set(d, r.y);
  const V xy = hn::Mul(x, y);
  const V one = hn::Set(d, 1.0f);
  const V wu = hn::LoadU(d, r.wu + (u - r.u_begin));
  const V w = hn::Mul(wu, hn::Set(d, r.wv));
  V iz = hn::Set(d, r.iz);
  if constexpr (kDepthMap) iz = hn::Div(one, hn::LoadU(d, r.depth + u));

  p[0] = w;
  if constexpr (kForm == JacobianForm::spline) {
    V du, dv;
    GradientSums<kFilter>(d, r.image + u, r.stride, du, dv);
    const V wix = hn::Mul(w, hn::Mul(du, hn::Set(d, r.kx)));
    const V wiy = hn::Mul(w, hn::Mul(dv, hn::Set(d, r.ky)));
    p[1] = hn::Mul(wix, iz);
    p[2] = hn::Mul(wiy, iz);
    p[3] = hn::Neg(hn::Mul(hn::MulAdd(x, wix, hn::Mul(y, wiy)), iz));
    p[4] = hn::NegMulSub(xy, wix, hn::Mul(hn::Set(d, 1.0f + r.y * r.y), wiy));
    p[5] = hn::MulAdd(hn::MulAdd(x, x, one), wix, hn::Mul(xy, wiy));
    p[6] = hn::MulSub(x, wiy, hn::Mul(y, wix));
  } else {
    const V gx = hn::Mul(hn::LoadU(d, r.gu + (u - r.u_begin)), hn::Set(d, r.wv));
    const V gy = hn::Mul(wu, hn::Set(d, r.gv));
    const V div_w = hn::Mul(w, hn::Add(iz, iz));  // w dLx/dx + w dLy/dy, first terms
    const V c4 = hn::MulAdd(gx, xy, hn::MulAdd(gy, hn::Set(d, 1.0f + r.y * r.y), hn::Mul(w, hn::Set(d, 3.0f * r.y))));
    const V c5 = hn::Neg(hn::MulAdd(gx, hn::MulAdd(x, x, one), hn::MulAdd(gy, xy, hn::Mul(w, hn::Mul(hn::Set(d, 3.0f), x)))));
    if constexpr (kDepthMap) {
      // grad(1/Z) by central differences, as 1/zr - 1/zl = (zl - zr) / (zl zr):
      // the depths are subtracted before any rounding, which keeps the
      // small difference accurate in float.
      const float* z = r.depth + u;
      const V zl = hn::LoadU(d, z - 1), zr = hn::LoadU(d, z + 1);
      const V zu = hn::LoadU(d, z - r.depth_stride), zd = hn::LoadU(d, z + r.depth_stride);
      const V izx = hn::Mul(hn::Set(d, r.half_px), hn::Div(hn::Sub(zl, zr), hn::Mul(zl, zr)));
      const V izy = hn::Mul(hn::Set(d, r.half_py), hn::Div(hn::Sub(zu, zd), hn::Mul(zu, zd)));
      p[1] = hn::Neg(hn::MulAdd(gx, iz, hn::Mul(w, izx)));
      p[2] = hn::Neg(hn::MulAdd(gy, iz, hn::Mul(w, izy)));
      p[3] = hn::MulAdd(hn::MulAdd(gx, x, hn::Mul(gy, y)), iz,
                        hn::MulAdd(w, hn::MulAdd(x, izx, hn::Mul(y, izy)), div_w));
    } else {
      p[1] = hn::Neg(hn::Mul(gx, iz));
      p[2] = hn::Neg(hn::Mul(gy, iz));
      p[3] = hn::MulAdd(hn::MulAdd(gx, x, hn::Mul(gy, y)), iz, div_w);
    }
    p[4] = c4;
    p[5] = c5;
    p[6] = hn::MulSub(gx, y, hn::Mul(gy, x));
  }
  p[7] = hn::Zero(d);
}

// Adds pixel rows first .. count - 1 of a block to the rows of their levels
// in window table 0; the block's pixel j goes to copy j mod kCopies.
HWY_INLINE void Scatter(const std::uint8_t* levels, int first, int count, const float* HWY_RESTRICT rows,
                        float* HWY_RESTRICT tables) {
  const RowTag d;
  constexpr int kL = static_cast<int>(hn::MaxLanes(RowTag()));
  for (int j = first; j < count; ++j) {
    float* t = tables + static_cast<std::size_t>(j & (kCopies - 1)) * kLevelFloats +
               static_cast<std::size_t>(levels[j]) * kRowFloats;
    const float* s = rows + j * kRowFloats;
    for (int o = 0; o < kRowFloats; o += kL) hn::StoreU(hn::Add(hn::LoadU(d, t + o), hn::LoadU(d, s + o)), d, t + o);
  }
}

// Adds the rows of a block of 8 pixels (quantities q, transposed in
// registers) to window table 0, pixel j to copy j mod kCopies.
#if HWY_TARGET != HWY_SCALAR
template <class D>
HWY_INLINE void ScatterRows(D d, const hn::Vec<D> (&q)[8], const std::uint8_t* levels,
                            float* const (&copies)[kCopies]) {
  hn::Vec<D> row[8];
  Transpose8(d, q, row);
  for (int j = 0; j < 8; ++j) {
    float* t = copies[j & (kCopies - 1)] + static_cast<std::size_t>(levels[j]) * kRowFloats;
    hn::Store(hn::Add(hn::Load(d, t), row[j]), d, t);
  }
}
#endif

// Doubles of one level row as vectors: halves of RowTag vectors.
#if HWY_TARGET == HWY_SCALAR
using LevelTag = hn::Rebind<double, RowTag>;
#else
using LevelTag = hn::Rebind<double, hn::Half<RowTag>>;
#endif
constexpr int kLevelVecs = static_cast<int>(kRowFloats / hn::MaxLanes(LevelTag()));

// Level l of one window's float tables (kN copies from `copies`), in double
// and cleared, plus its double level row when kSums. The copies are added in
// float first (one more rounding of partial sums, a quarter of the
// conversions), a row at a time.
template <int kN, bool kSums>
HWY_INLINE void TakeLevel(float* HWY_RESTRICT copies, const double* HWY_RESTRICT sums, int l,
                          hn::Vec<LevelTag> (&x)[kLevelVecs]) {
  const RowTag df;
  const LevelTag dd;
  constexpr int kL = static_cast<int>(hn::MaxLanes(df));
  constexpr int kD = static_cast<int>(hn::MaxLanes(dd));
  const std::size_t at = static_cast<std::size_t>(l) * kRowFloats;
  for (int p = 0; p < kRowFloats / kL; ++p) {
    float* row = copies + at + p * kL;
    auto f = hn::Load(df, row);
    hn::Store(hn::Zero(df), df, row);
    for (int c = 1; c < kN; ++c) {
      f = hn::Add(f, hn::Load(df, row + c * kLevelFloats));
      hn::Store(hn::Zero(df), df, row + c * kLevelFloats);
    }
#if HWY_TARGET == HWY_SCALAR
    x[p] = hn::PromoteTo(dd, f);
#else
    x[2 * p] = hn::PromoteTo(dd, hn::LowerHalf(f));
    x[2 * p + 1] = hn::PromoteTo(dd, hn::UpperHalf(hn::Half<RowTag>(), f));
#endif
  }
  if constexpr (kSums)
    for (int i = 0; i < kLevelVecs; ++i) x[i] = hn::Add(x[i], hn::Load(dd, sums + at + i * kD));
}

// Moves one window's float tables into its double level table `sums`, within
// a window, to keep each float accumulator short. The first flush of a
// window (kSums false) overwrites whatever `sums` held.
template <int kN, bool kSums>
HWY_NOINLINE void Flush(float* HWY_RESTRICT copies, double* HWY_RESTRICT sums) {
  const LevelTag dd;
  constexpr int kD = static_cast<int>(hn::MaxLanes(dd));
  for (int l = 0; l < kLevels; ++l) {
    hn::Vec<LevelTag> x[kLevelVecs];
    TakeLevel<kN, kSums>(copies, sums, l, x);
    for (int i = 0; i < kLevelVecs; ++i) hn::Store(x[i], dd, sums + static_cast<std::size_t>(l) * kRowFloats + i * kD);
  }
}

template <int kN>
void Flush(float* copies, double* sums, bool flushed) {
  if (flushed)
    Flush<kN, true>(copies, sums);
  else
    Flush<kN, false>(copies, sums);
}

// Ends a window: its level rows (the float tables, plus `sums` when it was
// flushed before) go onto its bins (columns as in histogram_pass.hpp), and
// the float tables are cleared. Levels map to bins in increasing runs (i0 is
// non-decreasing in the level), so each bin sums its run's rows and their
// f-weighted rows in vectors, then adds them to its table row once.
template <JacobianForm kForm, int kN, bool kSums>
HWY_NOINLINE void Finish(const Levels& lb, float* HWY_RESTRICT copies, const double* HWY_RESTRICT sums,
                         double* HWY_RESTRICT window_table) {
  const LevelTag dd;
  constexpr int kD = static_cast<int>(hn::MaxLanes(dd));
  constexpr int cols = tableColumns(kForm);
  HWY_ALIGN double sum[kRowFloats], fsum[kRowFloats];
  for (int first = 0; first < kLevels;) {
    const int bin = lb.i0[first];
    int end = first + 1;
    while (end < kLevels && lb.i0[end] == bin) ++end;
    hn::Vec<LevelTag> acc[kLevelVecs], facc[kLevelVecs];
    for (int i = 0; i < kLevelVecs; ++i) acc[i] = facc[i] = hn::Zero(dd);
    for (int l = first; l < end; ++l) {
      hn::Vec<LevelTag> x[kLevelVecs];
      TakeLevel<kN, kSums>(copies, sums, l, x);
      const auto f = hn::Set(dd, lb.f[l]);
      for (int i = 0; i < kLevelVecs; ++i) {
        acc[i] = hn::Add(acc[i], x[i]);
        facc[i] = hn::MulAdd(f, x[i], facc[i]);
      }
    }
    for (int i = 0; i < kLevelVecs; ++i) {
      hn::Store(acc[i], dd, sum + i * kD);
      hn::Store(facc[i], dd, fsum + i * kD);
    }
    double* b = window_table + static_cast<std::size_t>(bin) * cols;
    b[0] += sum[0];
    b[1] += fsum[0];
    for (int j = 0; j < 6; ++j) {
      b[2 + j] += sum[1 + j];
      if constexpr (kForm == JacobianForm::kernel) b[8 + j] += fsum[1 + j];
    }
    first = end;
  }
}

template <JacobianForm kForm, int kN>
void Finish(const Levels& lb, float* copies, const double* sums, bool flushed, double* window_table) {
  if (flushed)
    Finish<kForm, kN, true>(lb, copies, sums, window_table);
  else
    Finish<kForm, kN, false>(lb, copies, sums, window_table);
}

// What a pass shares between its windows.
struct Context {
  const HistogramPassInput* in;
  double* table;  // the call's whole table
  Scratch s;
  Levels lb;
  std::size_t window_floats;

  double* windowTable(int k) const { return table + static_cast<std::size_t>(k) * window_floats; }
};

static_assert(kRowFloats == kWalkRowFloats && kChainSlots == kWalkSlots && kFactorFloats == kWalkFactorFloats &&
              kWeightFloats == kWalkWeightFloats && kLevels == kWalkLevels && kCopies == kWalkCopies);

// Whether row[0 .. n) holds 8 equal pixels in a row, as every block row of
// one level the walk could merge does (WalkBlock's `flat`): each pixel
// compared with the next, 64 at a time on AVX-512, and 7 equal neighbours
// in a row looked for in the mask's bits. Targets with shorter vectors
// answer yes, which only makes the walk ask every block row.
bool HasEightEqual(const std::uint8_t* HWY_RESTRICT row, int n) {
  const hn::CappedTag<std::uint8_t, 64> d8;
  constexpr int kLanes = static_cast<int>(hn::MaxLanes(d8));
  constexpr int kRun = 8;
  if constexpr (kLanes < 32) {
    return true;
  } else {
    if (n - 1 < kLanes) return true;
    // Vectors overlap by kRun - 2 pairs so that no run falls between two;
    // the last one is shifted back to end at the row's last pair.
    for (int i = 0; i < n - 1; i += kLanes - (kRun - 2)) {
      const int at = std::min(i, n - 1 - kLanes);
      std::uint64_t bits = 0;
      hn::StoreMaskBits(d8, hn::Eq(hn::LoadU(d8, row + at), hn::LoadU(d8, row + at + 1)),
                        reinterpret_cast<std::uint8_t*>(&bits));
      bits &= bits >> 1;  // 2 equal pairs from bit j
      bits &= bits >> 2;  // 4
      bits &= bits >> 3;  // 7: 8 equal pixels
      if (bits != 0) return true;
    }
    return false;
  }
}

// The chained walk's pixels (chained_walk-inl.h) for a band of the image
// from a column: a pixel's row is its 8-bit level's; no weight.
struct IntensityPixels {
  static constexpr bool kFlatRuns = true;
  struct Row {
    static constexpr bool kWeighted = false;
    const std::uint8_t* HWY_RESTRICT levels;
    std::size_t offset(int c) const { return static_cast<std::size_t>(levels[c]) * kRowFloats; }
    template <int kN>
    bool uniform() const {
      static_assert(kN == 8);
      std::uint64_t word;
      std::memcpy(&word, levels, sizeof word);
      return word == levels[0] * 0x0101010101010101ull;
    }
  };
  const std::uint8_t* band;  // the band's first row, at the column
  std::ptrdiff_t stride;
  Row row(int r) const { return {band + r * stride}; }
};

// The kernel form with constant Z (docs/derivation.md [kernel-weight]) for
// windows sharing their columns. A pixel's c(x) is a sum of products of
// u-only and v-only factors: with a = wu, b = dwu px and x = (u - u0) / px
// per column, and wv, g = dwv py and y = (v - v0) / py per row, its 8 lanes
// (w, c_1..c_6, unused) are
//   F1(u) W1(v) + F2(u) W2(v)
//   F1 = [a, b, a, b x, b x, b (1 + x^2), b, 0]
//   F2 = [0, 0, 0, a, a, a x, a x, 0]
//   W1 = [wv, -wv/Z, -g/Z, wv/Z, wv y, -wv, wv y, 0]
//   W2 = [0, 0, 0, (g y + 2 wv)/Z, g (1 + y^2) + 3 wv y, -(g y + 3 wv), -g, 0].
// F1, F2 are tabulated once per chain and W1, W2 once per window row, in
// double, rounded to float; a pixel costs one multiply, one multiply-add and
// the table add per window that holds it, already in row layout.
//
// A window with a split row (hasSplit) is walked as two halves, the rows
// above the split and those below, each in its own table, on its own flush
// schedule, and ended on its own: the upper half's bins are added to the
// window's table, then the lower half's (docs/derivation.md
// [kernel-moments], "Threads"). A part that walks one half only ends it into
// its record (a zeroed table of the window's size), and histogramPassJoin
// adds the two records in the same order, so every window's table is the
// same whether one part walks it or two.
struct Piece {
  enum Kind : std::uint8_t { whole, upper, lower };
  int window;          // into the call's windows
  int v_begin, v_end;  // its rows
  int slot;
  Kind kind;
  double* record;  // where a cut window's half ends (upper or lower record), else null
};

// `pieces` (whole windows and halves sharing their columns, by first row)
// with their slots 0 .. kChainSlots - 1; bands are also cut at the rows
// `cuts` (sorted, where halves meet and no piece is cut), and a slot's pieces
// meet disjoint sets of those cut bands, so a band carries one piece per slot.
// Cutting a band where no piece spans changes no piece's order of adds.
void ChainPass(Context& cx, const Piece* pieces, int n, const int* cuts, int cut_count) {
  const HistogramPassInput& in = *cx.in;
  const Intrinsics& cam = in.camera;
  const Window& lead = in.windows[pieces[0].window];
  const int u_begin = lead.u_begin, u_end = lead.u_end, width = u_end - u_begin;
  const double iz = 1.0 / in.depth.constant_z;
  for (int i = 0; i < width; ++i) {
    const double a = lead.wu[i], b = lead.dwu[i] * cam.px, x = (u_begin + i - cam.u0) / cam.px;
    const double f1[kRowFloats] = {a, b, a, b * x, b * x, b * (1 + x * x), b, 0};
    const double f2[kRowFloats] = {0, 0, 0, a, a, a * x, a * x, 0};
    float* out = cx.s.factors + static_cast<std::size_t>(i) * kFactorFloats;
    for (int j = 0; j < kRowFloats; ++j) {
      out[j] = static_cast<float>(f1[j]);
      out[kRowFloats + j] = static_cast<float>(f2[j]);
    }
  }
  float* copies[kChainSlots];
  double* sums[kChainSlots];
  for (int s = 0; s < kChainSlots; ++s) {
    copies[s] = cx.s.tables + static_cast<std::size_t>(s) * kCopies * kLevelFloats;
    sums[s] = cx.s.sums + static_cast<std::size_t>(s) * kLevelFloats;
  }
  int v_first = pieces[0].v_begin, v_last = pieces[0].v_end;
  for (int i = 1; i < n; ++i) v_last = std::max(v_last, pieces[i].v_end);
  // Per slot: position in `pieces` of its next piece; its piece in the current
  // band (-1: none), visits since its last flush, whether it has one.
  int next[kChainSlots], active[kChainSlots], visits[kChainSlots];
  bool flushed[kChainSlots];
  for (int s = 0; s < kChainSlots; ++s) {
    next[s] = 0;
    while (next[s] < n && pieces[next[s]].slot != s) ++next[s];
    active[s] = -1;
  }
  std::uint8_t masks[kBandRows];
  for (int r0 = v_first, c = 0, r1; r0 < v_last; r0 = r1) {
    while (c < cut_count && cuts[c] <= r0) ++c;
    r1 = std::min((r0 / kBandRows + 1) * kBandRows, v_last);
    if (c < cut_count) r1 = std::min(r1, cuts[c]);
    for (int s = 0; s < kChainSlots; ++s)
      if (active[s] < 0 && next[s] < n && pieces[next[s]].v_begin < r1) {
        active[s] = next[s];
        visits[s] = 0;
        flushed[s] = false;
        do ++next[s];
        while (next[s] < n && pieces[next[s]].slot != s);
      }
    for (int v = r0; v < r1; ++v) {
      std::uint8_t mask = 0;
      float* w = cx.s.weights + (v - r0) * kWeightFloats;
      for (int s = 0; s < kChainSlots; ++s) {
        if (active[s] < 0) continue;
        const Piece& pc = pieces[active[s]];
        if (v < pc.v_begin || v >= pc.v_end) continue;
        const Window& win = in.windows[pc.window];
        mask |= static_cast<std::uint8_t>(1 << s);
        const double wv = win.wv[v - win.v_begin], g = win.dwv[v - win.v_begin] * cam.py, y = (v - cam.v0) / cam.py;
        const double w1[kRowFloats] = {wv, -wv * iz, -g * iz, wv * iz, wv * y, -wv, wv * y, 0};
        const double w2[kRowFloats] = {
            0, 0, 0, (g * y + 2 * wv) * iz, g * (1 + y * y) + 3 * wv * y, -(g * y + 3 * wv), -g, 0};
        for (int j = 0; j < kRowFloats; ++j) {
          w[s * 2 * kRowFloats + j] = static_cast<float>(w1[j]);
          w[s * 2 * kRowFloats + kRowFloats + j] = static_cast<float>(w2[j]);
        }
      }
      masks[v - r0] = mask;
    }
    const std::uint8_t* image = in.image.data + static_cast<std::ptrdiff_t>(r0) * in.image.stride;
    // Rows that may hold block rows of one level (WalkBlock).
    std::uint32_t flat = 0;
    if constexpr (kWalkColumns == 8)
      for (int v = r0; v < r1; ++v)
        if (masks[v - r0] != 0 && HasEightEqual(image + (v - r0) * in.image.stride + u_begin, width))
          flat |= std::uint32_t{1} << (v - r0);
    int u = u_begin;
    auto block = [&](auto columns) {
      WalkBlock<decltype(columns)::value>(IntensityPixels{image + u, in.image.stride}, r1 - r0, masks, cx.s.weights,
                                          cx.s.factors + static_cast<std::size_t>(u - u_begin) * kFactorFloats, u,
                                          copies, flat);
    };
    for (; u + kWalkColumns <= u_end; u += kWalkColumns) block(std::integral_constant<int, kWalkColumns>());
    for (; u < u_end; ++u) block(std::integral_constant<int, 1>());
    for (int s = 0; s < kChainSlots; ++s) {
      if (active[s] < 0) continue;
      const Piece& pc = pieces[active[s]];
      visits[s] += (std::min(r1, pc.v_end) - std::max(r0, pc.v_begin)) * width;
      if (pc.v_end <= r1) {
        double* out = pc.record ? pc.record : cx.windowTable(pc.window);
        if (pc.record) std::fill(out, out + cx.window_floats, 0.0);
        Finish<JacobianForm::kernel, kCopies>(cx.lb, copies[s], sums[s], flushed[s], out);
        active[s] = -1;
      } else if (visits[s] + (std::min(r1 + kBandRows, pc.v_end) - r1) * width > kFlushVisits) {
        // A piece goes on past a band's end only where the band grid ends the band.
        Flush<kCopies>(copies[s], sums[s], flushed[s]);
        visits[s] = 0;
        flushed[s] = true;
      }
    }
  }
}

// Zeroes lanes 0 .. n - 1 of every quantity.
template <class D>
HWY_INLINE void ZeroFirst(D d, int n, hn::Vec<D> (&q)[8]) {
  const auto keep = hn::Not(hn::FirstN(d, static_cast<std::size_t>(n)));
  for (auto& x : q) x = hn::IfThenElseZero(keep, x);
}

// One window on its own (spline form, or a depth map): vectors of pixels,
// transposed into rows, scattered into window table 0.
template <JacobianForm kForm, GradientFilter kFilter, bool kDepthMap>
void WindowPass(Context& cx, int k) {
  const HistogramPassInput& in = *cx.in;
  const Window& win = in.windows[k];
  const Scratch& s = cx.s;
  const RowTag d;
  const hn::CappedTag<float, 1> d1;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const Intrinsics& cam = in.camera;
  const int width = win.u_end - win.u_begin;

  RowParams r;
  r.stride = in.image.stride;
  r.depth_stride = in.depth.stride;
  r.wu = s.wu;
  r.gu = s.gu;
  r.iz = static_cast<float>(1.0 / in.depth.constant_z);
  r.kx = static_cast<float>(cam.px) * gradientScale(kFilter);
  r.ky = static_cast<float>(cam.py) * gradientScale(kFilter);
  r.half_px = static_cast<float>(0.5 * cam.px);
  r.half_py = static_cast<float>(0.5 * cam.py);
  r.u0 = static_cast<float>(cam.u0);
  r.inv_px = static_cast<float>(1.0 / cam.px);
  for (int i = 0; i < width; ++i) {
    s.wu[i] = static_cast<float>(win.wu[i]);
    if constexpr (kForm == JacobianForm::kernel) s.gu[i] = static_cast<float>(win.dwu[i] * cam.px);
  }
  r.u_begin = win.u_begin;
  [[maybe_unused]] float* copies[kCopies];
  for (int c = 0; c < kCopies; ++c) copies[c] = s.tables + static_cast<std::size_t>(c) * kLevelFloats;
  int visits = 0;
  bool flushed = false;
  for (int v = win.v_begin; v < win.v_end; ++v) {
    r.image = in.image.data + static_cast<std::ptrdiff_t>(v) * in.image.stride;
    if constexpr (kDepthMap) r.depth = in.depth.data + static_cast<std::ptrdiff_t>(v) * in.depth.stride;
    r.wv = static_cast<float>(win.wv[v - win.v_begin]);
    if constexpr (kForm == JacobianForm::kernel) r.gv = static_cast<float>(win.dwv[v - win.v_begin] * cam.py);
    r.y = static_cast<float>((v - cam.v0) / cam.py);
    // Blocks of pixels; the last is shifted back to end at u_end, so that no
    // load leaves the window, and the lanes of pixels the blocks before it
    // added are zeroed (adding a zero row changes no sum).
    int u = win.u_begin;
#if HWY_TARGET != HWY_SCALAR && HWY_MAX_BYTES >= 64
    // Where vectors hold 16 lanes, blocks of 16 pixels: their quantities in
    // 16 lanes (half the instructions), transposed and added as two blocks
    // of 8.
    const hn::CappedTag<float, 2 * kRowFloats> d16;
    if constexpr (hn::MaxLanes(d16) == 2 * kRowFloats && hn::MaxLanes(RowTag()) == kRowFloats) {
      if (width >= 2 * kRowFloats)
        for (; u < win.u_end; u += 2 * kRowFloats) {
          const int start = std::min(u, win.u_end - 2 * kRowFloats);
          hn::Vec<decltype(d16)> q16[8];
          ComputeQuantities<kForm, kFilter, kDepthMap>(d16, r, start, q16);
          if (start < u) ZeroFirst(d16, u - start, q16);
          hn::Vec<RowTag> q[8];
          for (int c = 0; c < 8; ++c) q[c] = hn::LowerHalf(q16[c]);
          ScatterRows(d, q, r.image + start, copies);
          for (int c = 0; c < 8; ++c) q[c] = hn::UpperHalf(d, q16[c]);
          ScatterRows(d, q, r.image + start + kRowFloats, copies);
        }
    }
#endif
#if HWY_TARGET != HWY_SCALAR
    // Blocks of 8 transposed in registers.
    if constexpr (hn::MaxLanes(RowTag()) == kRowFloats) {
      if (width >= kRowFloats)
        for (; u < win.u_end; u += kRowFloats) {
          const int start = std::min(u, win.u_end - kRowFloats);
          hn::Vec<RowTag> q[8];
          ComputeQuantities<kForm, kFilter, kDepthMap>(d, r, start, q);
          if (start < u) ZeroFirst(d, u - start, q);
          ScatterRows(d, q, r.image + start, copies);
        }
    }
#endif
    // Other vector widths, and windows narrower than a vector: rows
    // transposed through memory.
    if (width >= lanes) {
      for (; u < win.u_end; u += lanes) {
        const int start = std::min(u, win.u_end - lanes);
        hn::Vec<RowTag> q[8];
        ComputeQuantities<kForm, kFilter, kDepthMap>(d, r, start, q);
        StoreRows8(d, q, s.rows);
        Scatter(r.image + start, u - start, lanes, s.rows, s.tables);
      }
    }
    for (; u < win.u_end; ++u) {
      hn::Vec<decltype(d1)> q[8];
      ComputeQuantities<kForm, kFilter, kDepthMap>(d1, r, u, q);
      StoreRows8(d1, q, s.rows);
      Scatter(r.image + u, 0, 1, s.rows, s.tables);
    }
    visits += width;
    if (visits + width > kFlushVisits && v + 1 < win.v_end) {
      Flush<kCopies>(s.tables, s.sums, flushed);
      visits = 0;
      flushed = true;
    }
  }
  Finish<kForm, kCopies>(cx.lb, s.tables, s.sums, flushed, cx.windowTable(k));
}

template <JacobianForm kForm, bool kDepthMap>
void WindowsOnTheirOwn(Context& cx, const Plan& p) {
  auto each = [&](auto filter) {
    constexpr GradientFilter kFilter = decltype(filter)::value;
    for (int i = 0; i < p.count; ++i) WindowPass<kForm, kFilter, kDepthMap>(cx, p.index[i]);
  };
  using F = GradientFilter;
  if constexpr (kForm == JacobianForm::kernel) {
    each(std::integral_constant<F, F::central>());  // the kernel form never reads the image gradient
  } else {
    switch (cx.in->gradient) {
      case F::central: return each(std::integral_constant<F, F::central>());
      case F::sobel: return each(std::integral_constant<F, F::sobel>());
      case F::visp7: return each(std::integral_constant<F, F::visp7>());
    }
  }
}

// Walks one segment of a ChainPlan: the segment's windows, or their halves in
// it, cut into chains (ChainPass). In order of first row, each window's
// pieces take the first slots whose previous pieces have left the bands they
// meet, or the window waits for a later chain. `records`: the batch's records.
void Chains(Context& cx, const ChainPlan& cp, const Segment& sg, double* records) {
  const Window* windows = cx.in->windows;
  bool taken[kMaxBatch] = {};
  Piece pieces[2 * kMaxBatch];
  // Split rows where the segment's halves meet (halvesMeetAt).
  int cuts[kMaxBatch], cut_count = 0;
  for (int i = sg.first; i < sg.end; ++i) {
    const Window& w = windows[cp.index[i]];
    if (hasSplit(w) && halvesMeetAt(windows, cp.index, sg.first, sg.end, w.v_split)) cuts[cut_count++] = w.v_split;
  }
  std::sort(cuts, cuts + cut_count);
  cut_count = static_cast<int>(std::unique(cuts, cuts + cut_count) - cuts);
  // Bands of the walk, cut at those rows, numbered in order.
  auto band = [&](int row) {
    return row / kBandRows + static_cast<int>(std::count_if(cuts, cuts + cut_count,
                                                            [&](int c) { return c <= row && c % kBandRows != 0; }));
  };
  auto inside = [&](int a, int b) { return a >= sg.v_from && b <= sg.v_to; };
  int left = 0;
  for (int i = sg.first; i < sg.end; ++i) {
    const Window& w = windows[cp.index[i]];
    taken[i - sg.first] =
        !inside(w.v_begin, w.v_end) && !(hasSplit(w) && (inside(w.v_begin, w.v_split) || inside(w.v_split, w.v_end)));
    left += !taken[i - sg.first];
  }
  while (left > 0) {
    int n = 0, last_band[kChainSlots];
    std::fill(last_band, last_band + kChainSlots, -1);
    for (int i = sg.first; i < sg.end; ++i) {
      if (taken[i - sg.first]) continue;
      const int k = cp.index[i];
      const Window& w = windows[k];
      double* record =
          cp.record[i] >= 0 ? records + 2 * static_cast<std::size_t>(cp.record[i]) * cx.window_floats : nullptr;
      Piece mine[2];
      int count = 0;
      if (!hasSplit(w)) {
        mine[count++] = {k, w.v_begin, w.v_end, -1, Piece::whole, nullptr};
      } else {
        if (inside(w.v_begin, w.v_split)) mine[count++] = {k, w.v_begin, w.v_split, -1, Piece::upper, record};
        if (inside(w.v_split, w.v_end))
          mine[count++] = {k, w.v_split, w.v_end, -1, Piece::lower, record ? record + cx.window_floats : nullptr};
      }
      int bands[kChainSlots];
      std::copy(last_band, last_band + kChainSlots, bands);
      bool fits = true;
      for (int j = 0; j < count && fits; ++j) {
        fits = false;
        for (int s = 0; s < kChainSlots && !fits; ++s)
          if (bands[s] < band(mine[j].v_begin)) {
            bands[s] = band(mine[j].v_end - 1);
            mine[j].slot = s;
            fits = true;
          }
      }
      if (!fits) continue;
      std::copy(bands, bands + kChainSlots, last_band);
      for (int j = 0; j < count; ++j) pieces[n++] = mine[j];
      taken[i - sg.first] = true;
      --left;
    }
    ChainPass(cx, pieces, n, cuts, cut_count);
  }
}

int HistogramPassTarget(const HistogramPassInput& in, double* table, float* scratch, int part, int parts, double* join,
                        int* ended) {
  Context cx;
  cx.in = &in;
  cx.table = table;
  cx.s = carve(scratch, in.image.width);
  cx.window_floats = static_cast<std::size_t>(in.bins) * tableColumns(in.form);
  std::fill(cx.s.tables, cx.s.tables + kTableFloats, 0.0f);
  levelBins(in.bins, &cx.lb);
  const bool depth_map = in.depth.data != nullptr;
  // A window this part ends is started from zero, and listed.
  int count = 0;
  auto zero = [&](int k) {
    std::fill(cx.windowTable(k), cx.windowTable(k) + cx.window_floats, 0.0);
    if (ended) ended[count] = k;
    ++count;
  };
  double* records = join;
  for (int first = 0; first < in.window_count; first += kMaxBatch) {
    const int n = std::min(kMaxBatch, in.window_count - first);
    if (chainedWalk(in)) {
      ChainPlan cp;
      planChains(in.windows, first, n, part, parts, join != nullptr, &cp);
      // Empty windows keep zero tables (part 0's); the others are started
      // from zero by the part that ends them, cut ones by histogramPassJoin.
      if (part == 0)
        for (int k = first; k < first + n; ++k)
          if (pixelCount(in.windows[k]) == 0) zero(k);
      for (int g = 0; g < cp.segment_count; ++g) {
        const Segment& sg = cp.segments[g];
        for (int i = sg.first; i < sg.end; ++i) {
          const Window& w = in.windows[cp.index[i]];
          if (cp.record[i] < 0 && w.v_begin >= sg.v_from && w.v_end <= sg.v_to) zero(cp.index[i]);
        }
        Chains(cx, cp, sg, records);
      }
      if (records) records += 2 * static_cast<std::size_t>(cp.cut_count) * cx.window_floats;
      continue;
    }
    Plan p;
    plan(in.windows, first, n, part, parts, &p);
    // Empty windows keep zero tables; the others are started from zero.
    int kept = 0;
    for (int i = 0; i < p.count; ++i) {
      zero(p.index[i]);
      if (pixelCount(in.windows[p.index[i]]) > 0) p.index[kept++] = p.index[i];
    }
    p.count = kept;
    if (in.form == JacobianForm::kernel)
      WindowsOnTheirOwn<JacobianForm::kernel, true>(cx, p);
    else if (depth_map)
      WindowsOnTheirOwn<JacobianForm::spline, true>(cx, p);
    else
      WindowsOnTheirOwn<JacobianForm::spline, false>(cx, p);
  }
  return count;
}

std::int64_t DispatchedTarget() { return HWY_TARGET; }

}  // namespace histvs::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace histvs::kernels {

HWY_EXPORT(HistogramPassTarget);
HWY_EXPORT(DispatchedTarget);

std::size_t histogramScratchFloats(const HistogramPassInput& in) {
  return histogram_simd::scratchFloats(in.image.width);
}

std::size_t histogramJoinDoubles(const HistogramPassInput& in, int parts) {
  if (parts <= 1 || !histogram_simd::chainedWalk(in)) return 0;
  std::size_t records = 0;
  for (int first = 0; first < in.window_count; first += histogram_simd::kMaxBatch) {
    histogram_simd::ChainPlan cp;
    histogram_simd::planChains(in.windows, first, std::min(histogram_simd::kMaxBatch, in.window_count - first), 0,
                               parts, true, &cp);
    records += 2 * static_cast<std::size_t>(cp.cut_count);
  }
  return records * static_cast<std::size_t>(in.bins) * tableColumns(in.form);
}

int histogramPass(const HistogramPassInput& in, double* table, float* scratch, int part, int parts, double* join,
                  int* ended) {
  if (parts < 1 || part < 0 || part >= parts) return 0;
  if (!in.float_image) return HWY_DYNAMIC_DISPATCH(HistogramPassTarget)(in, table, scratch, part, parts, join, ended);
  // The reference, one window at a time, for the windows of this part.
  int count = 0;
  const std::size_t per_window = static_cast<std::size_t>(in.bins) * tableColumns(in.form);
  for (int first = 0; first < in.window_count; first += histogram_simd::kMaxBatch) {
    histogram_simd::Plan p;
    histogram_simd::plan(in.windows, first, std::min(histogram_simd::kMaxBatch, in.window_count - first), part, parts,
                         &p);
    for (int i = 0; i < p.count; ++i) {
      HistogramPassInput one = in;
      one.windows = in.windows + p.index[i];
      one.window_count = 1;
      histogramPassScalar(one, table + static_cast<std::size_t>(p.index[i]) * per_window);
      if (ended) ended[count] = p.index[i];
      ++count;
    }
  }
  return count;
}

void histogramPassJoin(const HistogramPassInput& in, double* table, const double* join, int parts) {
  if (!join || parts <= 1 || !histogram_simd::chainedWalk(in)) return;
  const std::size_t per_window = static_cast<std::size_t>(in.bins) * tableColumns(in.form);
  const double* records = join;
  for (int first = 0; first < in.window_count; first += histogram_simd::kMaxBatch) {
    histogram_simd::ChainPlan cp;
    histogram_simd::planChains(in.windows, first, std::min(histogram_simd::kMaxBatch, in.window_count - first), 0,
                               parts, true, &cp);
    // The upper half's bins, then the lower half's, added to zero as ChainPass
    // adds them to a window it walks whole.
    for (int j = 0; j < cp.cut_count; ++j, records += 2 * per_window) {
      double* t = table + static_cast<std::size_t>(cp.cut[j]) * per_window;
      for (std::size_t i = 0; i < per_window; ++i) {
        t[i] = 0.0;
        t[i] += records[i];
        t[i] += records[per_window + i];
      }
    }
  }
}

namespace {

// What the CPU runs, read before any forceTarget mock can hide it.
std::int64_t cpuTargets() {
  static const std::int64_t targets = hwy::SupportedTargets();
  return targets;
}

}  // namespace

std::vector<SimdTarget> compiledTargets() {
  const std::int64_t cpu = cpuTargets();
  std::vector<SimdTarget> out;
  for (std::int64_t rest = HWY_TARGETS; rest != 0; rest &= rest - 1) {
    const std::int64_t id = rest & -rest;
    out.push_back({id, hwy::TargetName(id), (cpu & id) != 0});
  }
  return out;
}

bool forceTarget(std::int64_t id) {
  const bool single = id > 0 && (id & (id - 1)) == 0;
  if (!single || (id & HWY_TARGETS) == 0 || (id & cpuTargets()) == 0) return false;
  hwy::SetSupportedTargetsForTest(id);
  return true;
}

void resetTarget() {
  cpuTargets();
  hwy::SetSupportedTargetsForTest(0);
}

std::string activeTarget() { return hwy::TargetName(HWY_DYNAMIC_DISPATCH(DispatchedTarget)()); }

}  // namespace histvs::kernels
#endif  // HWY_ONCE
