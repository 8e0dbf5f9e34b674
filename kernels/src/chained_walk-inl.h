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
// pass's M is 1 and costs nothing.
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

// kCB columns from column u over a band of `rows` rows: F1, F2 of column
// u + c at factors + c kWalkFactorFloats, loaded once; band row r carries
// the slots of masks[r] with their W1, W2 at weights + r kWalkWeightFloats,
// and its pixels from pixels.row(r); copies[s] is slot s's first copy.
template <int kCB, class Pixels>
HWY_INLINE void WalkBlock(const Pixels& pixels, int rows, const std::uint8_t* HWY_RESTRICT masks,
                          const float* HWY_RESTRICT weights, const float* HWY_RESTRICT factors, int u,
                          float* const (&copies)[kWalkSlots]) {
  const RowTag d;
  constexpr int kL = static_cast<int>(hn::MaxLanes(d));
  WalkVec F1[kCB][kWalkParts], F2[kCB][kWalkParts];
  for (int c = 0; c < kCB; ++c)
    for (int p = 0; p < kWalkParts; ++p) {
      F1[c][p] = hn::LoadU(d, factors + c * kWalkFactorFloats + p * kL);
      F2[c][p] = hn::LoadU(d, factors + c * kWalkFactorFloats + kWalkRowFloats + p * kL);
    }
  static_assert(kWalkCopies == 2);
  float* tables[kWalkSlots][kWalkCopies];
  for (int s = 0; s < kWalkSlots; ++s) {
    tables[s][0] = copies[s] + (u & 1) * kWalkCopyFloats;
    tables[s][1] = copies[s] + ((u + 1) & 1) * kWalkCopyFloats;
  }
  for (int r = 0; r < rows; ++r) {
    const auto row = pixels.row(r);
    const float* w = weights + r * kWalkWeightFloats;
    switch (masks[r]) {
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
}

}  // namespace histvs::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // HISTVS_KERNELS_CHAINED_WALK_INL_H_
