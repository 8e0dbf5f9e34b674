// Vectorised texture sampling along a homography line, compiled once per
// Highway target by foreach_target.h. A vector of doubles holds one sample
// per lane with the scalar reference's arithmetic (fused multiply-adds where
// the target has them); the four taps of a sample come as two 32-bit words,
// one starting at the top-left texel (taps 0 and 1 in its bytes 0 and 1),
// one ending at the bottom-right texel (taps 2 and 3 in its bytes 2 and 3).
#include <algorithm>
#include <cstdlib>

#include "histvs_kernels/texture_sampling.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "texture_sampling_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace histvs::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// The 32-bit words of a vector of samples. Where the samples read one or two
// texture rows and a span of at most kSpan texels (most of a view that is
// not minified or rotated far about the optical axis: along a line the
// texture coordinates are monotonic, so the first and last samples bound the
// span), byte lookups in two overlapping 16-byte loads fetch them; elsewhere
// gathers. Both bring the same bytes.
template <class DI>
struct TapWords {
  // A word starting at texel j < kSplit of the span lies in the first load
  // (bytes [0, 16)), one starting at j >= kSplit in the second (bytes
  // [kSecond, kSecond + 16)).
  static constexpr int kSplit = 13, kSecond = 12, kSpan = kSecond + 12;
  hn::Vec<DI> top, bottom;

  HWY_INLINE TapWords(DI di, const TextureView& tex, hn::Vec<DI> iu, hn::Vec<DI> iv) {
    const int lanes = static_cast<int>(hn::Lanes(di));
    const int u_first = hn::GetLane(iu), u_last = hn::ExtractLane(iu, lanes - 1);
    const int v_first = hn::GetLane(iv), v_last = hn::ExtractLane(iv, lanes - 1);
    const int base = std::min(u_first, u_last), v_low = std::min(v_first, v_last);
    // The bottom word starts 2 texels left of its sample and reads at most
    // kSpan + 4 bytes, which must stay inside the texture's last row.
    // Samples may straddle two texture rows: those of the upper one read rows
    // v_low + 1 and v_low + 2 (v_low + 2 <= rows - 1 as iv <= rows - 2).
    if (lanes >= 4 && std::abs(v_last - v_first) <= 1 && std::abs(u_last - u_first) <= kSpan &&
        base + kSpan + 2 <= tex.cols) {
      const hn::Repartition<std::uint8_t, DI> db;
      const auto j = hn::Sub(iu, hn::Set(di, base));
      // Byte k of a lane's word is texel j + k: j's low byte spread over the
      // lane's four bytes, plus k.
      alignas(64) static constexpr std::uint8_t kSpread[64] = {
          0,  0,  0,  0,  4,  4,  4,  4,  8,  8,  8,  8,  12, 12, 12, 12, 0,  0,  0,  0,  4,  4,
          4,  4,  8,  8,  8,  8,  12, 12, 12, 12, 0,  0,  0,  0,  4,  4,  4,  4,  8,  8,  8,  8,
          12, 12, 12, 12, 0,  0,  0,  0,  4,  4,  4,  4,  8,  8,  8,  8,  12, 12, 12, 12};
      const auto first = hn::Add(hn::BitCast(di, hn::TableLookupBytes(hn::BitCast(db, j), hn::Load(db, kSpread))),
                                 hn::Set(di, 0x03020100));
      // A lookup's indices are out of its 16 bytes only in the lanes it is
      // not chosen for; every target reads them inside the vector.
      const auto from_first = hn::BitCast(db, first);
      const auto from_second = hn::BitCast(db, hn::Sub(first, hn::Set(di, kSecond * 0x01010101)));
      const auto in_first = hn::Lt(j, hn::Set(di, kSplit));
      // A span of fewer than kSplit texels (a magnified view) is all in the
      // first load.
      const bool one_load = std::abs(u_last - u_first) < kSplit;
      auto words = [&](const std::uint8_t* p) {
        const auto low = hn::BitCast(di, hn::TableLookupBytes(hn::LoadDup128(db, p), from_first));
        if (one_load) return low;
        return hn::IfThenElse(in_first, low,
                              hn::BitCast(di, hn::TableLookupBytes(hn::LoadDup128(db, p + kSecond), from_second)));
      };
      const std::uint8_t* row = tex.data + static_cast<std::size_t>(v_low) * tex.step + base;
      top = words(row);
      bottom = words(row + tex.step - 2);
      if (v_first != v_last) {
        const auto upper = hn::Gt(iv, hn::Set(di, v_low));
        top = hn::IfThenElse(upper, words(row + tex.step), top);
        bottom = hn::IfThenElse(upper, words(row + 2 * tex.step - 2), bottom);
      }
      return;
    }
    const auto offset = hn::Add(hn::Mul(iv, hn::Set(di, static_cast<std::int32_t>(tex.step))), iu);
    top = hn::GatherOffset(di, reinterpret_cast<const std::int32_t*>(tex.data), offset);
    bottom = hn::GatherOffset(di, reinterpret_cast<const std::int32_t*>(tex.data + tex.step - 2), offset);
  }
};

// Samples [m, last) in whole vectors of d; returns the first sample left.
// The line's and the outputs' fields are copied into locals: the stores
// through byte pointers could alias them and would reload them every vector.
template <bool kPixels, class D>
HWY_INLINE int SampleVectors(D d, const TextureView& texture, const TextureLine& l, int m,
                             const TexturePixels& pixels, double* grey) {
  const hn::Rebind<std::int32_t, D> di;
  const hn::Rebind<std::uint32_t, D> du;
  const hn::Rebind<float, D> df;
  const hn::Rebind<std::uint8_t, D> d8;
  const TextureView tex = texture;
  const int lanes = static_cast<int>(hn::Lanes(d)), last = l.last;
  float* const depth = pixels.depth;
  std::uint8_t* const image = pixels.image;
  const auto a0 = hn::Set(d, l.a0), a1 = hn::Set(d, l.a1);
  const auto b0 = hn::Set(d, l.b0), b1 = hn::Set(d, l.b1);
  const auto d0 = hn::Set(d, l.d0), d1 = hn::Set(d, l.d1);
  const auto zero = hn::Zero(d), one = hn::Set(d, 1.0), half = hn::Set(d, 0.5), no = hn::Set(d, l.no);
  const auto umax = hn::Set(d, tex.cols - 1.0), vmax = hn::Set(d, tex.rows - 1.0);
  const auto u0max = hn::Set(di, tex.cols - 2), v0max = hn::Set(di, tex.rows - 2);
  const auto byte = hn::Set(di, 0xff);
  auto mm = hn::Add(hn::Set(d, m), hn::Iota(d, 0));
  for (; m + lanes <= last; m += lanes, mm = hn::Add(mm, hn::Set(d, lanes))) {
    const auto r = hn::Div(one, hn::MulAdd(d1, mm, d0));
    const auto tu = hn::Min(hn::Max(hn::Mul(hn::MulAdd(a1, mm, a0), r), zero), umax);
    const auto tv = hn::Min(hn::Max(hn::Mul(hn::MulAdd(b1, mm, b0), r), zero), vmax);
    const auto iu = hn::Min(hn::DemoteTo(di, tu), u0max);
    const auto iv = hn::Min(hn::DemoteTo(di, tv), v0max);
    const auto fa = hn::Sub(tu, hn::PromoteTo(d, iu)), fb = hn::Sub(tv, hn::PromoteTo(d, iv));
    const TapWords<decltype(di)> w(di, tex, iu, iv);
    const auto p00 = hn::PromoteTo(d, hn::And(w.top, byte));
    const auto p01 = hn::PromoteTo(d, hn::And(hn::ShiftRight<8>(w.top), byte));
    const auto p10 = hn::PromoteTo(d, hn::And(hn::ShiftRight<16>(w.bottom), byte));
    const auto p11 = hn::PromoteTo(d, hn::BitCast(di, hn::ShiftRight<24>(hn::BitCast(du, w.bottom))));
    const auto t = hn::MulAdd(fa, hn::Sub(p01, p00), p00);
    const auto bt = hn::MulAdd(fa, hn::Sub(p11, p10), p10);
    const auto g = hn::MulAdd(fb, hn::Sub(bt, t), t);
    if constexpr (kPixels) {
      hn::StoreU(hn::DemoteTo(df, hn::Mul(no, r)), df, depth + m);
      // g + 1/2 lies in [0, 256): truncating is rounding, and keeping the
      // low byte of each lane keeps it.
      hn::StoreU(hn::TruncateTo(d8, hn::BitCast(du, hn::DemoteTo(di, hn::Add(g, half)))), d8, image + m);
    } else {
      hn::StoreU(g, d, grey + m);
    }
  }
  return m;
}

// Whole vectors, then (on targets wider than 4 doubles) 4 at a time, then the
// scalar reference for the rest.
template <bool kPixels>
void SampleLine(const TextureView& tex, const TextureLine& l, const TexturePixels& pixels, double* grey) {
  int m = l.first;
#if HWY_TARGET != HWY_SCALAR
  m = SampleVectors<kPixels>(hn::ScalableTag<double>(), tex, l, m, pixels, grey);
  if (hn::Lanes(hn::ScalableTag<double>()) > 4) m = SampleVectors<kPixels>(hn::CappedTag<double, 4>(), tex, l, m, pixels, grey);
#endif
  TextureLine rest = l;
  rest.first = m;
  if constexpr (kPixels)
    sampleTexturePixelsScalar(tex, rest, pixels);
  else
    sampleTextureGreyScalar(tex, rest, grey);
}

void SampleTexturePixelsTarget(const TextureView& tex, const TextureLine& l, const TexturePixels& pixels) {
  SampleLine<true>(tex, l, pixels, nullptr);
}

void SampleTextureGreyTarget(const TextureView& tex, const TextureLine& l, double* grey) {
  SampleLine<false>(tex, l, {}, grey);
}

}  // namespace histvs::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace histvs::kernels {
namespace {

// The vector passes read 32-bit words at the taps: they need at least 2 x 2
// texels, and offsets that 32 bits reach.
bool vectorisable(const TextureView& tex) {
  return tex.cols >= 2 && tex.rows >= 2 && static_cast<double>(tex.rows) * static_cast<double>(tex.step) < 2147483647.0;
}

}  // namespace

HWY_EXPORT(SampleTexturePixelsTarget);
HWY_EXPORT(SampleTextureGreyTarget);

void sampleTexturePixels(const TextureView& texture, const TextureLine& line, const TexturePixels& out) {
  if (!vectorisable(texture)) return sampleTexturePixelsScalar(texture, line, out);
  HWY_DYNAMIC_DISPATCH(SampleTexturePixelsTarget)(texture, line, out);
}

void sampleTextureGrey(const TextureView& texture, const TextureLine& line, double* grey) {
  if (!vectorisable(texture)) return sampleTextureGreyScalar(texture, line, grey);
  HWY_DYNAMIC_DISPATCH(SampleTextureGreyTarget)(texture, line, grey);
}

}  // namespace histvs::kernels
#endif  // HWY_ONCE
