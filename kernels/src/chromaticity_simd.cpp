// Vectorised chromaticity planes, compiled once per Highway target by
// foreach_target.h: up to eight pixels per step, in float, where every
// intermediate is an exact integer until the one division (see
// chromaticity.hpp); a row's last partial step goes through a small stack
// buffer so that nothing is read or written beyond the row.
#include <algorithm>
#include <cstdint>
#include <cstring>

#include "histvs_kernels/chromaticity.hpp"

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "chromaticity_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "simd_common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace histvs::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using Tag = hn::CappedTag<float, 8>;

HWY_INLINE hn::Vec<Tag> Rounded(Tag d, hn::Vec<Tag> q) {
  const hn::RebindToSigned<Tag> di;
  return hn::ConvertTo(d, hn::ConvertTo(di, hn::Add(q, hn::Set(d, 0.5f))));
}

// r and g of Lanes(d) pixels.
HWY_INLINE void Rg(Tag d, hn::Vec<Tag> r, hn::Vec<Tag> g, hn::Vec<Tag> b, hn::Vec<Tag>& first,
                   hn::Vec<Tag>& second) {
  const auto s = hn::Add(hn::Add(r, g), b);
  const auto black = hn::Eq(s, hn::Zero(d));
  const auto denominator = hn::IfThenElse(black, hn::Set(d, 1.0f), s);
  const auto k = hn::Set(d, 255.0f), grey = hn::Set(d, 85.0f);
  first = hn::IfThenElse(black, grey, Rounded(d, hn::Div(hn::Mul(k, r), denominator)));
  second = hn::IfThenElse(black, grey, Rounded(d, hn::Div(hn::Mul(k, g), denominator)));
}

// Hue and saturation of Lanes(d) pixels, the sextants chosen as the scalar
// reference does (red first, then green, on ties).
HWY_INLINE void Hs(Tag d, hn::Vec<Tag> r, hn::Vec<Tag> g, hn::Vec<Tag> b, hn::Vec<Tag>& first,
                   hn::Vec<Tag>& second) {
  const auto hi = hn::Max(hn::Max(r, g), b), lo = hn::Min(hn::Min(r, g), b);
  const auto c = hn::Sub(hi, lo);
  const auto grey = hn::Eq(c, hn::Zero(d));
  const auto one = hn::Set(d, 1.0f);
  const auto c1 = hn::IfThenElse(grey, one, c), hi1 = hn::IfThenElse(grey, one, hi);
  const auto red = hn::Eq(hi, r), green = hn::Eq(hi, g);
  const auto from_red = hn::Add(hn::Sub(g, b), hn::IfThenElseZero(hn::Lt(g, b), hn::Mul(hn::Set(d, 6.0f), c)));
  const auto from_green = hn::Add(hn::Sub(b, r), hn::Mul(hn::Set(d, 2.0f), c));
  const auto from_blue = hn::Add(hn::Sub(r, g), hn::Mul(hn::Set(d, 4.0f), c));
  const auto sixths = hn::IfThenElse(red, from_red, hn::IfThenElse(green, from_green, from_blue));
  const auto h = hn::Div(hn::Mul(hn::Set(d, 256.0f), sixths), hn::Mul(hn::Set(d, 6.0f), c1));
  const hn::RebindToSigned<Tag> di;
  const auto turn = hn::And(hn::ConvertTo(di, hn::Add(h, hn::Set(d, 0.5f))), hn::Set(di, 255));
  first = hn::IfThenElse(grey, hn::Zero(d), hn::ConvertTo(d, turn));
  second = hn::IfThenElse(grey, hn::Zero(d), Rounded(d, hn::Div(hn::Mul(hn::Set(d, 255.0f), c), hi1)));
}

HWY_INLINE void Store(Tag, hn::Vec<Tag> x, std::uint8_t* p) {
  const hn::Rebind<std::uint8_t, Tag> d8;
  const hn::RebindToSigned<Tag> di;
  hn::StoreU(hn::DemoteTo(d8, hn::ConvertTo(di, x)), d8, p);
}

void ChromaticityTarget(const ColourImage& in, ChromaticitySpace space, std::uint8_t* first, std::uint8_t* second,
                        std::ptrdiff_t out_stride) {
  const Tag d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  auto step = [&](const std::uint8_t* r, const std::uint8_t* g, const std::uint8_t* b, std::uint8_t* o1,
                  std::uint8_t* o2) {
    hn::Vec<Tag> a, c;
    if (space == ChromaticitySpace::rg)
      Rg(d, LoadPixels(d, r), LoadPixels(d, g), LoadPixels(d, b), a, c);
    else
      Hs(d, LoadPixels(d, r), LoadPixels(d, g), LoadPixels(d, b), a, c);
    Store(d, a, o1);
    Store(d, c, o2);
  };
  for (int v = 0; v < in.height; ++v) {
    const std::ptrdiff_t i = v * in.stride, o = v * out_stride;
    int u = 0;
    for (; u + lanes <= in.width; u += lanes)
      step(in.r + i + u, in.g + i + u, in.b + i + u, first + o + u, second + o + u);
    if (u < in.width) {
      const auto n = static_cast<std::size_t>(in.width - u);
      std::uint8_t buf[5][8] = {};
      std::memcpy(buf[0], in.r + i + u, n);
      std::memcpy(buf[1], in.g + i + u, n);
      std::memcpy(buf[2], in.b + i + u, n);
      step(buf[0], buf[1], buf[2], buf[3], buf[4]);
      std::memcpy(first + o + u, buf[3], n);
      std::memcpy(second + o + u, buf[4], n);
    }
  }
}

}  // namespace histvs::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace histvs::kernels {

HWY_EXPORT(ChromaticityTarget);

void chromaticity(const ColourImage& in, ChromaticitySpace space, std::uint8_t* first, std::uint8_t* second,
                  std::ptrdiff_t out_stride) {
  HWY_DYNAMIC_DISPATCH(ChromaticityTarget)(in, space, first, second, out_stride);
}

}  // namespace histvs::kernels
#endif  // HWY_ONCE
