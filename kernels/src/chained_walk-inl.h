// The chained walk, shared by the intensity pass's kernel form (ChainPass in
// histogram_pass_simd.cpp, docs/derivation.md [kernel-weight]) and the
// orientation level pass (LevelPass in orientation_pass_simd.cpp,
// [orientation-level-moments]). Windows with the same columns are walked
// together over a band of image rows, in blocks of a few columns whose
// F1(u), F2(u) stay in registers while the band's rows go by; each pixel adds
//   M (F1(u) W1(v) + F2(u) W2(v))      (lane-wise, 8 lanes)
// to its row of the table of every window (slot) that holds its image row.
// A slot's table is kWalkCopies copies of kWalkLevels rows, a pixel adding
// to the copy of its column's parity (so that neighbours do not wait on each
// other's adds). A pixel source says which row of a copy is a pixel's (its
// level) and, when the walk is weighted, its lanes' weight M; the intensity
// pass's M is 1 and costs nothing. Block rows whose pixels share one level
// (flat patches) are summed in registers first (UniformRun below).
//
// Re-included once per Highway target by foreach_target.h, hence the toggled
// include guard instead of #pragma once.
#if defined(HISTVS_KERNELS_CHAINED_WALK_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef HISTVS_KERNELS_CHAINED_WALK_INL_H_
#undef HISTVS_KERNELS_CHAINED_WALK_INL_H_
#else
#define HISTVS_KERNELS_CHAINED_WALK_INL_H_
#endif

#include <cstddef>
#include <cstdint>

#include <hwy/highway.h>

#include "simd_common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace histvs::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

constexpr int kWalkRowFloats = 8;  // a table row: 8 sums
constexpr int kWalkSlots = 3;      // windows of a chain one band can carry
constexpr int kWalkLevels = 256;   // rows of a table copy
constexpr int kWalkCopies = 2;
constexpr std::size_t kWalkCopyFloats = static_cast<std::size_t>(kWalkLevels) * kWalkRowFloats;
// Per column: F1, then F2. Per band row: each slot's W1, then W2.
constexpr int kWalkFactorFloats = 2 * kWalkRowFloats;
constexpr int kWalkWeightFloats = kWalkSlots * 2 * kWalkRowFloats;

using WalkVec = hn::Vec<RowTag>;
constexpr int kWalkParts = static_cast<int>(kWalkRowFloats / hn::MaxLanes(RowTag()));
// Columns per block: as many as keep F1 and F2 of every column in registers
// with room for the weights (32 vector registers on AVX-512, 16 elsewhere).
constexpr int kWalkColumns = HWY_MAX(1, (HWY_TARGET <= HWY_AVX3 && HWY_ARCH_X86 ? 8 : 4) / kWalkParts);

// One image row of a block of kCB columns, adding to the tables of the
// slots in kMask; `w` is the row's W1, W2 of each slot, `tables[s]` slot
// s's copy for block column c at tables[s][c & 1], `row` the pixel source's
// row (offset(c): the float offset of column c's row in a copy; weight(c, M)
// when Row::kWeighted).
template <int kMask, int kCB, class Row>
HWY_INLINE void WalkRow(const Row& row, const WalkVec (&F1)[kCB][kWalkParts], const WalkVec (&F2)[kCB][kWalkParts],
                        const float* HWY_RESTRICT w, float* const (&tables)[kWalkSlots][kWalkCopies]) {
  const RowTag d;
  constexpr int kL = static_cast<int>(hn::MaxLanes(d));
  WalkVec W1[kWalkSlots][kWalkParts], W2[kWalkSlots][kWalkParts];
  for (int s = 0; s < kWalkSlots; ++s)
    for (int p = 0; p < kWalkParts; ++p) {
      const bool on = (kMask >> s) & 1;
      W1[s][p] = on ? hn::Load(d, w + s * 2 * kWalkRowFloats + p * kL) : hn::Zero(d);
      W2[s][p] = on ? hn::Load(d, w + s * 2 * kWalkRowFloats + kWalkRowFloats + p * kL) : hn::Zero(d);
    }
  for (int c = 0; c < kCB; ++c) {
    const std::size_t at = row.offset(c);
    WalkVec M[kWalkParts];
    if constexpr (Row::kWeighted) row.weight(c, M);
    for (int s = 0; s < kWalkSlots; ++s) {
      if (!((kMask >> s) & 1)) continue;
      float* HWY_RESTRICT t = tables[s][c & 1] + at;
      for (int p = 0; p < kWalkParts; ++p) {
        WalkVec r = hn::MulAdd(F2[c][p], W2[s][p], hn::Mul(F1[c][p], W1[s][p]));
        if constexpr (Row::kWeighted) r = hn::Mul(M[p], r);
        hn::StoreU(hn::Add(hn::LoadU(d, t + p * kL), r), d, t + p * kL);
      }
    }
  }
}

// WalkRow for the slots of `mask`.
template <int kCB, class Row>
HWY_INLINE void WalkRowOf(const Row& row, unsigned mask, const WalkVec (&F1)[kCB][kWalkParts],
                          const WalkVec (&F2)[kCB][kWalkParts], const float* HWY_RESTRICT w,
                          float* const (&tables)[kWalkSlots][kWalkCopies]) {
  switch (mask) {
    case 1: WalkRow<1, kCB>(row, F1, F2, w, tables); break;
    case 2: WalkRow<2, kCB>(row, F1, F2, w, tables); break;
    case 3: WalkRow<3, kCB>(row, F1, F2, w, tables); break;
    case 4: WalkRow<4, kCB>(row, F1, F2, w, tables); break;
    case 5: WalkRow<5, kCB>(row, F1, F2, w, tables); break;
    case 6: WalkRow<6, kCB>(row, F1, F2, w, tables); break;
    case 7: WalkRow<7, kCB>(row, F1, F2, w, tables); break;
    default: break;
  }
}

// Rows of one level (a flat patch: a textureless wall, a saturated view).
// Added pixel by pixel, each add to the same table row would wait for the
// one before it (the default pass took 2.2 times as long on a uniform frame
// as on the Klimt view). Such a block row's pixels are summed in registers
// instead,
//   sum_c (F1_c W1 + F2_c W2) = (sum_c F1_c) W1 + (sum_c F2_c) W2,
// and so are the block's next such rows while they keep the level; the
// sums go to copy 0 of the block when the level changes and at the block's
// end. Unweighted walks only.
struct UniformRun {
  WalkVec G1, G2;           // the block's sums of F1 and F2
  WalkVec acc[kWalkSlots];  // the run's sums per slot
  std::size_t at = 0;       // the run's level row
  unsigned slots = 0;       // slots the run added to
};

HWY_INLINE void FlushRun(UniformRun& run, float* const (&tables)[kWalkSlots][kWalkCopies]) {
  const RowTag d;
  for (int s = 0; s < kWalkSlots; ++s) {
    if (!((run.slots >> s) & 1)) continue;
    float* HWY_RESTRICT t = tables[s][0] + run.at;
    hn::StoreU(hn::Add(hn::LoadU(d, t), run.acc[s]), d, t);
    run.acc[s] = hn::Zero(d);
  }
  run.slots = 0;
}

HWY_INLINE void AddUniformRow(std::size_t at, unsigned mask, const float* HWY_RESTRICT w, UniformRun& run,
                              float* const (&tables)[kWalkSlots][kWalkCopies]) {
  const RowTag d;
  if (run.slots != 0 && at != run.at) FlushRun(run, tables);
  run.at = at;
  for (int s = 0; s < kWalkSlots; ++s) {
    if (!((mask >> s) & 1)) continue;
    const WalkVec W1 = hn::Load(d, w + s * 2 * kWalkRowFloats);
    const WalkVec W2 = hn::Load(d, w + s * 2 * kWalkRowFloats + kWalkRowFloats);
    run.acc[s] = hn::MulAdd(run.G2, W2, hn::MulAdd(run.G1, W1, run.acc[s]));
  }
  run.slots |= mask;
}

// Loads a block's F1, F2 (column u + c at factors + c kWalkFactorFloats)
// and points tables[s][c & 1] at slot s's copy for block column c.
template <int kCB>
HWY_INLINE void BlockSetup(const float* HWY_RESTRICT factors, int u, float* const (&copies)[kWalkSlots],
                           WalkVec (&F1)[kCB][kWalkParts], WalkVec (&F2)[kCB][kWalkParts],
                           float* (&tables)[kWalkSlots][kWalkCopies]) {
  const RowTag d;
  constexpr int kL = static_cast<int>(hn::MaxLanes(d));
  for (int c = 0; c < kCB; ++c)
    for (int p = 0; p < kWalkParts; ++p) {
      F1[c][p] = hn::LoadU(d, factors + c * kWalkFactorFloats + p * kL);
      F2[c][p] = hn::LoadU(d, factors + c * kWalkFactorFloats + kWalkRowFloats + p * kL);
    }
  static_assert(kWalkCopies == 2);
  // A slot the caller leaves unused has no copies (nullptr): it stays
  // nullptr, as no mask names it, and no offset is applied to it.
  for (int s = 0; s < kWalkSlots; ++s) {
    tables[s][0] = copies[s] == nullptr ? nullptr : copies[s] + (u & 1) * kWalkCopyFloats;
    tables[s][1] = copies[s] == nullptr ? nullptr : copies[s] + ((u + 1) & 1) * kWalkCopyFloats;
  }
}

// kCB columns from column u over a band of `rows` rows: F1, F2 of column
// u + c at factors + c kWalkFactorFloats, loaded once; band row r carries
// the slots of masks[r] with their W1, W2 at weights + r kWalkWeightFloats,
// and its pixels from pixels.row(r); copies[s] is slot s's first copy.
// Bit r of `flat` says band row r may hold block rows of one level (which
// the pixel source's uniform<kCB>() tells, Pixels::kFlatRuns; blocks of 8
// columns); a band without any is walked without asking.
template <int kCB, class Pixels>
HWY_INLINE void WalkBlock(const Pixels& pixels, int rows, const std::uint8_t* HWY_RESTRICT masks,
                          const float* HWY_RESTRICT weights, const float* HWY_RESTRICT factors, int u,
                          float* const (&copies)[kWalkSlots], std::uint32_t flat = 0) {
  WalkVec F1[kCB][kWalkParts], F2[kCB][kWalkParts];
  float* tables[kWalkSlots][kWalkCopies];
  BlockSetup<kCB>(factors, u, copies, F1, F2, tables);
  if constexpr (Pixels::kFlatRuns && kCB == 8 && kWalkParts == 1) {
    if (flat != 0) {
      static_assert(!decltype(pixels.row(0))::kWeighted, "the merged sums leave out a per-pixel weight");
      const RowTag d;
      UniformRun run;
      run.G1 = F1[0][0];
      run.G2 = F2[0][0];
      for (int c = 1; c < kCB; ++c) {
        run.G1 = hn::Add(run.G1, F1[c][0]);
        run.G2 = hn::Add(run.G2, F2[c][0]);
      }
      for (auto& a : run.acc) a = hn::Zero(d);
      for (int r = 0; r < rows; ++r) {
        const auto row = pixels.row(r);
        const float* w = weights + r * kWalkWeightFloats;
        if (((flat >> r) & 1) && masks[r] != 0 && row.template uniform<kCB>())
          AddUniformRow(row.offset(0), masks[r], w, run, tables);
        else
          WalkRowOf<kCB>(row, masks[r], F1, F2, w, tables);
      }
      FlushRun(run, tables);
      return;
    }
  }
  for (int r = 0; r < rows; ++r)
    WalkRowOf<kCB>(pixels.row(r), masks[r], F1, F2, weights + r * kWalkWeightFloats, tables);
}

}  // namespace histvs::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // HISTVS_KERNELS_CHAINED_WALK_INL_H_
