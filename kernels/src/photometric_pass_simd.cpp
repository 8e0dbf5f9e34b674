// Vectorised photometric passes (docs/derivation.md [luminance-interaction],
// [normal-equations], [robust-pixels]), compiled once per Highway target by
// foreach_target.h. At constant depth (MomentPass) columns of pixels sum
// the products of their gradients and errors times powers of y and x, from
// which H, g and sum e^2 follow ([photometric-moments]); with a depth map
// (AccumulateBlock) vectors of pixels compute L_I and e = I - I* and
// accumulate the 21 distinct entries of H, the 6 of g and sum e^2. Float
// lanes are moved into double often enough to keep rounding near 1e-6. The
// robust pass weighs each pixel by Tukey's biweight of e, from the median
// and MAD that the error histogram pass gives (photometric_pass.hpp).
#include "histvs_kernels/simd.hpp"

#include <algorithm>
#include <cstdint>
#include <type_traits>

#ifndef HISTVS_KERNELS_PHOTOMETRIC_PASS_SIMD_SHARED_
#define HISTVS_KERNELS_PHOTOMETRIC_PASS_SIMD_SHARED_
namespace histvs::kernels::photometric_simd {

constexpr int kSums = 21 + 6 + 1;  // upper triangle of H, g, sum e^2
// Vectors accumulated per lane before the move into double: few enough that
// float rounding stays near 1e-6 relative and that sum e^2 (at most
// kFlushBlocks * 255^2 per lane) stays an exact float integer.
constexpr int kFlushBlocks = 128;

// Interleaved copies of the error histogram, chosen by column: errors of
// neighbouring pixels, often equal, go to different copies, so an increment
// need not wait for the previous one's store.
constexpr int kHistogramCopies = 8;

struct RowParams {
  const std::uint8_t* current = nullptr;   // pixel (0, v)
  const std::uint8_t* desired = nullptr;   // pixel (0, v)
  const std::uint8_t* gradient = nullptr;  // pixel (0, v) of the image L_I is taken from
  std::ptrdiff_t gradient_stride = 0;
  const float* depth = nullptr;  // depth at (0, v), null for constant Z
  float y = 0, iz = 0;
  float kx = 0, ky = 0;  // px, py times the filter's normalisation
  float u0 = 0, inv_px = 0;
  float median = 0, inv_cut = 0;  // robust pass: r = (e - median) inv_cut
};

// The moment form at constant depth (docs/derivation.md [photometric-moments]).
// Products p of a pixel: du du, du dv, dv dv, e du, e dv (each times Tukey's
// weight in the robust pass) and e e, with du, dv the filter's integer sums.
// A column of lanes sums p y^j over its rows for j <= kYDegree[p]; the pass
// then weighs each lane's sums by its x^i, i <= kXDegree[p], into the
// moments M_p[i][j] = sum p x^i y^j, from which H and g follow.
constexpr int kProducts = 6;
constexpr int kXDegree[kProducts] = {4, 3, 2, 2, 1, 0};
constexpr int kYDegree[kProducts] = {2, 3, 4, 1, 2, 0};
constexpr int kColumnSums = 3 + 4 + 5 + 2 + 3 + 1;
constexpr int kColumnOffset[kProducts] = {0, 3, 7, 12, 14, 17};
constexpr int kMoments = 5 * 3 + 4 * 4 + 3 * 5 + 3 * 2 + 2 * 3 + 1;
constexpr int kMomentOffset[kProducts] = {0, 15, 31, 46, 52, 58};
// Rows a column sums in float before the move into double: e^2 <= 255^2
// over 128 rows stays an exact float integer, and rounding near 1e-6.
constexpr int kBandRows = 128;
// Bands whose moments a lane sums in float before the move into double.
constexpr int kMomentBands = 16;

constexpr int momentIndex(int p, int i, int j) { return kMomentOffset[p] + i * (kYDegree[p] + 1) + j; }

// L_I's entries as A_a ix + B_a iy, A_a and B_a sums of c iz^k x^i y^j
// (docs/derivation.md [photometric-moments], 1/Z = iz). Constants, so that
// the compiler unrolls addFromMoments into straight-line code (as loops over
// run-time tables it took 5% of the library's photometric frame).
struct Monomial {
  int c, k, i, j;
};
struct Polynomial {
  Monomial term[2];
  int terms;
};
constexpr Polynomial kA[6] = {{{{1, 1, 0, 0}}, 1},  {{}, 0}, {{{-1, 1, 1, 0}}, 1}, {{{-1, 0, 1, 1}}, 1},
                              {{{1, 0, 0, 0}, {1, 0, 2, 0}}, 2}, {{{-1, 0, 0, 1}}, 1}};
constexpr Polynomial kB[6] = {{{}, 0}, {{{1, 1, 0, 0}}, 1}, {{{-1, 1, 0, 1}}, 1}, {{{-1, 0, 0, 0}, {-1, 0, 0, 2}}, 2},
                              {{{1, 0, 1, 1}}, 1}, {{{1, 0, 1, 0}}, 1}};
constexpr Polynomial kOne = {{{1, 0, 0, 0}}, 1};

// H (upper triangle), g and sum e^2 into total[kSums] from the moments of
// the integer sums du, dv (ix = kx du, iy = ky dv).
inline void addFromMoments(const double* M, double iz, double kx, double ky, double* total) {
  const double iz_power[3] = {1.0, iz, iz * iz};
  const double scale[kProducts] = {kx * kx, kx * ky, ky * ky, kx, ky, 1.0};
  // sum over the pixels of P Q p, p the product of their gradients numbered p.
  auto pair = [&](const Polynomial& P, const Polynomial& Q, int p) {
    double s = 0;
    for (int a = 0; a < P.terms; ++a)
      for (int b = 0; b < Q.terms; ++b) {
        const Monomial &m = P.term[a], &n = Q.term[b];
        s += m.c * n.c * iz_power[m.k + n.k] * M[momentIndex(p, m.i + n.i, m.j + n.j)];
      }
    return s * scale[p];
  };
  int k = 0;
  for (int a = 0; a < 6; ++a)
    for (int b = a; b < 6; ++b, ++k)
      total[k] += pair(kA[a], kA[b], 0) + pair(kA[a], kB[b], 1) + pair(kB[a], kA[b], 1) + pair(kB[a], kB[b], 2);
  for (int a = 0; a < 6; ++a, ++k) total[k] += pair(kA[a], kOne, 3) + pair(kB[a], kOne, 4);
  total[k] += M[momentIndex(5, 0, 0)];
}

}  // namespace histvs::kernels::photometric_simd
#endif  // HISTVS_KERNELS_PHOTOMETRIC_PASS_SIMD_SHARED_

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "photometric_pass_simd.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/highway.h>

#include "simd_common-inl.h"

HWY_BEFORE_NAMESPACE();
namespace histvs::kernels::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using namespace histvs::kernels::photometric_simd;

template <class D>
using Accumulators = LaneSums<kSums, D>;

// Tukey's biweight of the errors e (photometric_pass.hpp): with
// r = (e - median) inv_cut, (1 - r^2)^2 where |r| < 1, else 0.
template <class D>
HWY_INLINE hn::Vec<D> TukeyWeight(D d, hn::Vec<D> e, hn::Vec<D> median, hn::Vec<D> inv_cut) {
  const auto r = hn::Mul(hn::Sub(e, median), inv_cut);
  const auto t = hn::NegMulAdd(r, r, hn::Set(d, 1.0f));  // 1 - r^2, positive exactly when |r| < 1
  return hn::IfThenElseZero(hn::Gt(t, hn::Zero(d)), hn::Mul(t, t));
}

// Pixels u + skip .. u + Lanes(d) of the row; the first `skip` lanes were
// counted by the previous block and are zeroed (their e and gradient, which
// makes L_I zero too). kRobust weighs each pixel's L_I^T L_I and L_I^T e by
// Tukey's biweight of its error (photometric_pass.hpp).
template <GradientFilter kFilter, bool kDepthMap, bool kRobust, class D>
HWY_INLINE void AccumulateBlock(D d, const RowParams& r, int u, int skip, Accumulators<D>& acc, double* total) {
  using V = hn::Vec<D>;
  V du, dv;
  GradientSums<kFilter>(d, r.gradient + u, r.gradient_stride, du, dv);
  V ix = hn::Mul(du, hn::Set(d, r.kx));
  V iy = hn::Mul(dv, hn::Set(d, r.ky));
  V e = hn::Sub(LoadPixels(d, r.current + u), LoadPixels(d, r.desired + u));
  if (skip > 0) {
    const auto keep = hn::Not(hn::FirstN(d, static_cast<std::size_t>(skip)));
    ix = hn::IfThenElseZero(keep, ix);
    iy = hn::IfThenElseZero(keep, iy);
    e = hn::IfThenElseZero(keep, e);
  }
  const V one = hn::Set(d, 1.0f);
  V iz = hn::Set(d, r.iz);
  if constexpr (kDepthMap) iz = hn::Div(one, hn::LoadU(d, r.depth + u));
  const V x = hn::Mul(hn::Iota(d, static_cast<float>(u) - r.u0), hn::Set(d, r.inv_px));
  const V y = hn::Set(d, r.y);
  const V xy = hn::Mul(x, y);

  // docs/derivation.md [luminance-interaction]: L_I = -(Ix Lx + Iy Ly).
  const V li[6] = {hn::Mul(ix, iz),
                   hn::Mul(iy, iz),
                   hn::Neg(hn::Mul(hn::MulAdd(x, ix, hn::Mul(y, iy)), iz)),
                   hn::NegMulSub(xy, ix, hn::Mul(hn::Set(d, 1.0f + r.y * r.y), iy)),
                   hn::MulAdd(hn::MulAdd(x, x, one), ix, hn::Mul(xy, iy)),
                   hn::MulSub(x, iy, hn::Mul(y, ix))};
  // wl = w L_I (the robust pass) or L_I.
  V wl[6];
  if constexpr (kRobust) {
    const V w = TukeyWeight(d, e, hn::Set(d, r.median), hn::Set(d, r.inv_cut));
    for (int a = 0; a < 6; ++a) wl[a] = hn::Mul(w, li[a]);
  } else {
    for (int a = 0; a < 6; ++a) wl[a] = li[a];
  }
  int i = 0;
  for (int a = 0; a < 6; ++a)
    for (int b = a; b < 6; ++b, ++i) acc.sum[i] = hn::MulAdd(wl[a], li[b], acc.sum[i]);
  for (int a = 0; a < 6; ++a, ++i) acc.sum[i] = hn::MulAdd(wl[a], e, acc.sum[i]);
  acc.sum[i] = hn::MulAdd(e, e, acc.sum[i]);
  if (++acc.blocks >= kFlushBlocks) acc.flushInto(d, total);
}

// The widest vectors of the target, up to 16 lanes: the pass has no rows to
// transpose, and on AVX-512 the 16-lane form measured 1.45x faster than 8
// lanes (fewer instructions per pixel: the pass is bound by their issue).
using PixelTag = hn::CappedTag<float, 16>;

// The constant-depth pass in its moment form (docs/derivation.md
// [photometric-moments]): a column of Lanes(d) pixels walks down a band of
// rows, summing its products times powers of y in kColumnSums registers (no
// L_I, and no sums spilled to memory: AccumulateBlock's 28 sums were, on
// AVX-512); at the band's end the sums, times the lanes' powers of x, go
// into lane-wise moments. The last column is shifted back to end at the
// border, its first lanes zeroed, as in AccumulateBlock. Measured at
// 320 x 240 (histvs_bench kernel/photometric, ViSP's filter): 26.1 us
// against 66.9 us for AccumulateBlock's per-pixel form.
template <GradientFilter kFilter, bool kRobust>
void MomentPass(const PhotometricPassInput& in, const TukeyScale& scale, double* total) {
  using V = hn::Vec<PixelTag>;
  const PixelTag d;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const Intrinsics& cam = in.camera;
  const GreyImage& gimg = in.gradient_from_desired ? in.desired : in.current;
  const int u_begin = in.border, u_end = in.current.width - in.border;
  const int v_begin = in.border, v_end = in.current.height - in.border;
  const V median = hn::Set(d, static_cast<float>(scale.median));
  const V inv_cut = hn::Set(d, static_cast<float>(1.0 / scale.cut));
  const V one = hn::Set(d, 1.0f);
  const V inv_px = hn::Set(d, static_cast<float>(1.0 / cam.px));

  // Lane-wise float moments (but sum e^2), moved into M every kMomentBands
  // bands.
  HWY_ALIGN float moments[kMoments - 1][hn::MaxLanes(d)] = {};
  double M[kMoments] = {};
  int bands = 0;
  auto moveMoments = [&] {
    for (int k = 0; k < kMoments - 1; ++k) {
      M[k] += hn::GetLane(hn::SumOfLanes(d, hn::Load(d, moments[k])));
      hn::Store(hn::Zero(d), d, moments[k]);
    }
    bands = 0;
  };
  // Powers y, y^2, y^3, y^4 of a band's rows, read by every column (from
  // memory, a broadcast costs a load, not a shuffle); computed in double
  // vectors, since every call makes its own table and a caller may cut an
  // image into several calls.
  const hn::ScalableTag<double> dw;
  const hn::Rebind<float, decltype(dw)> dfw;
  static_assert(kBandRows % hn::MaxLanes(dw) == 0);
  HWY_ALIGN float powers[4][kBandRows];
  const auto inv_py = hn::Set(dw, 1.0 / cam.py);
  for (int v0 = v_begin; v0 < v_end; v0 += kBandRows) {
    const int v1 = std::min(v0 + kBandRows, v_end);
    for (int r = 0; r < v1 - v0; r += static_cast<int>(hn::Lanes(dw))) {
      const auto y = hn::Mul(hn::Iota(dw, v0 + r - cam.v0), inv_py);
      auto yk = y;
      for (int k = 0; k < 4; ++k, yk = hn::Mul(yk, y)) hn::Store(hn::DemoteTo(dfw, yk), dfw, powers[k] + r);
    }
    for (int u = u_begin; u < u_end; u += lanes) {
      const int start = std::min(u, u_end - lanes);
      const auto keep = hn::Not(hn::FirstN(d, static_cast<std::size_t>(u - start)));
      const bool masked = start != u;
      V s[kColumnSums];
      for (V& x : s) x = hn::Zero(d);
      for (int v = v0; v < v1; ++v) {
        V du, dv;
        GradientSums<kFilter>(d, gimg.data + static_cast<std::ptrdiff_t>(v) * gimg.stride + start, gimg.stride, du,
                              dv);
        V e = hn::Sub(LoadPixels(d, in.current.data + static_cast<std::ptrdiff_t>(v) * in.current.stride + start),
                      LoadPixels(d, in.desired.data + static_cast<std::ptrdiff_t>(v) * in.desired.stride + start));
        if (masked) {
          du = hn::IfThenElseZero(keep, du);
          dv = hn::IfThenElseZero(keep, dv);
          e = hn::IfThenElseZero(keep, e);
        }
        V wdu = du, wdv = dv;
        if constexpr (kRobust) {
          const V w = TukeyWeight(d, e, median, inv_cut);
          wdu = hn::Mul(w, du);
          wdv = hn::Mul(w, dv);
        }
        const V products[kProducts] = {hn::Mul(du, wdu), hn::Mul(du, wdv), hn::Mul(dv, wdv),
                                       hn::Mul(e, wdu),  hn::Mul(e, wdv),  hn::Mul(e, e)};
        const int r = v - v0;
        const V y[4] = {hn::Set(d, powers[0][r]), hn::Set(d, powers[1][r]), hn::Set(d, powers[2][r]),
                        hn::Set(d, powers[3][r])};
        for (int p = 0; p < kProducts; ++p) {
          V* sp = s + kColumnOffset[p];
          sp[0] = hn::Add(products[p], sp[0]);
          for (int j = 1; j <= kYDegree[p]; ++j) sp[j] = hn::MulAdd(products[p], y[j - 1], sp[j]);
        }
      }
      const V x = hn::Mul(hn::Iota(d, static_cast<float>(start - cam.u0)), inv_px);
      const V x2 = hn::Mul(x, x);
      const V xp[5] = {one, x, x2, hn::Mul(x2, x), hn::Mul(x2, x2)};
      for (int p = 0; p < kProducts - 1; ++p)
        for (int j = 0; j <= kYDegree[p]; ++j)
          for (int i = 0; i <= kXDegree[p]; ++i) {
            float* m = moments[momentIndex(p, i, j)];
            hn::Store(hn::MulAdd(xp[i], s[kColumnOffset[p] + j], hn::Load(d, m)), d, m);
          }
      // sum e^2, an exact float integer per band, straight into double.
      HWY_ALIGN float ee[hn::MaxLanes(d)];
      hn::Store(s[kColumnSums - 1], d, ee);
      for (int l = 0; l < lanes; ++l) M[kMoments - 1] += ee[l];
      if (++bands >= kMomentBands) moveMoments();
    }
  }
  moveMoments();
  addFromMoments(M, 1.0 / in.depth.constant_z, cam.px * gradientScale(kFilter), cam.py * gradientScale(kFilter),
                 total);
}

template <GradientFilter kFilter, bool kDepthMap, bool kRobust>
void Pass(const PhotometricPassInput& in, const TukeyScale& scale, double* total) {
  const PixelTag d;
  const hn::CappedTag<float, 1> d1;
  const int lanes = static_cast<int>(hn::Lanes(d));
  const Intrinsics& cam = in.camera;
  const GreyImage& gimg = in.gradient_from_desired ? in.desired : in.current;
  const int u_begin = in.border, u_end = in.current.width - in.border;
  const int width = u_end - u_begin;

  RowParams r;
  r.gradient_stride = gimg.stride;
  r.iz = static_cast<float>(1.0 / in.depth.constant_z);
  r.kx = static_cast<float>(cam.px) * gradientScale(kFilter);
  r.ky = static_cast<float>(cam.py) * gradientScale(kFilter);
  r.u0 = static_cast<float>(cam.u0);
  r.inv_px = static_cast<float>(1.0 / cam.px);
  r.median = static_cast<float>(scale.median);
  r.inv_cut = static_cast<float>(1.0 / scale.cut);

  Accumulators<PixelTag> acc(d);
  Accumulators<hn::CappedTag<float, 1>> acc1(d1);
  for (int v = in.border; v < in.current.height - in.border; ++v) {
    r.current = in.current.data + static_cast<std::ptrdiff_t>(v) * in.current.stride;
    r.desired = in.desired.data + static_cast<std::ptrdiff_t>(v) * in.desired.stride;
    r.gradient = gimg.data + static_cast<std::ptrdiff_t>(v) * gimg.stride;
    if constexpr (kDepthMap) r.depth = in.depth.data + static_cast<std::ptrdiff_t>(v) * in.depth.stride;
    r.y = static_cast<float>((v - cam.v0) / cam.py);
    if (width >= lanes) {
      // The last block is shifted back to end at u_end (see AccumulateBlock).
      for (int u = u_begin; u < u_end; u += lanes) {
        const int start = std::min(u, u_end - lanes);
        AccumulateBlock<kFilter, kDepthMap, kRobust>(d, r, start, u - start, acc, total);
      }
    } else {
      for (int u = u_begin; u < u_end; ++u) AccumulateBlock<kFilter, kDepthMap, kRobust>(d1, r, u, 0, acc1, total);
    }
  }
  acc.flushInto(d, total);
  acc1.flushInto(d1, total);
}

template <bool kRobust>
void NormalEquationsTarget(const PhotometricPassInput& in, const TukeyScale& scale, PhotometricNormalEquations* out) {
  *out = PhotometricNormalEquations{};
  if (in.current.width - 2 * in.border <= 0 || in.current.height - 2 * in.border <= 0) return;
  double total[kSums] = {};
  const bool depth_map = in.depth.data != nullptr;
  auto run = [&](auto filter) {
    constexpr GradientFilter kFilter = decltype(filter)::value;
    if (depth_map)
      Pass<kFilter, true, kRobust>(in, scale, total);
    else if (in.current.width - 2 * in.border >= static_cast<int>(hn::Lanes(PixelTag())))
      MomentPass<kFilter, kRobust>(in, scale, total);
    else
      Pass<kFilter, false, kRobust>(in, scale, total);
  };
  switch (in.gradient) {
    case GradientFilter::central:
      run(std::integral_constant<GradientFilter, GradientFilter::central>());
      break;
    case GradientFilter::sobel:
      run(std::integral_constant<GradientFilter, GradientFilter::sobel>());
      break;
    case GradientFilter::visp7:
      run(std::integral_constant<GradientFilter, GradientFilter::visp7>());
      break;
  }
  int i = 0;
  for (int a = 0; a < 6; ++a)
    for (int b = a; b < 6; ++b, ++i) out->H[a * 6 + b] = out->H[b * 6 + a] = total[i];
  for (int a = 0; a < 6; ++a, ++i) out->g[a] = total[i];
  out->sum_squared_error = total[i];
  out->pixel_count = static_cast<long>(photometricPixelCount(in));
}

void PhotometricPassTarget(const PhotometricPassInput& in, PhotometricNormalEquations* out) {
  NormalEquationsTarget<false>(in, TukeyScale{}, out);
}

void RobustPhotometricPassTarget(const PhotometricPassInput& in, const TukeyScale& scale,
                                 PhotometricNormalEquations* out) {
  NormalEquationsTarget<true>(in, scale, out);
}

// The error histogram: vectors of pixels give e + 255 as 16-bit indices,
// which kHistogramCopies interleaved histograms count, added at the end.
void ErrorHistogramTarget(const PhotometricPassInput& in, PhotometricErrorHistogram* out) {
  *out = PhotometricErrorHistogram{};
  const int u_begin = in.border, u_end = in.current.width - in.border;
  if (u_end <= u_begin || in.current.height - 2 * in.border <= 0) return;
  const hn::CappedTag<std::int16_t, 16> d16;
  const hn::Rebind<std::uint8_t, decltype(d16)> d8;
  const hn::RebindToUnsigned<decltype(d16)> du16;
  const int lanes = static_cast<int>(hn::Lanes(d16));
  std::uint32_t copies[kHistogramCopies][kErrorLevels] = {};
  // A row's indices are stored in chunks and counted by a loop of their
  // own: counted straight from the vector, each index took an extraction
  // into an integer register (vpextrw), 22.6 us at 320 x 240 against 19.0.
  constexpr int kChunk = 256;
  HWY_ALIGN std::uint16_t index[kChunk];
  const auto offset = hn::Set(d16, 255);
  for (int v = in.border; v < in.current.height - in.border; ++v) {
    const std::uint8_t* cur = in.current.data + static_cast<std::ptrdiff_t>(v) * in.current.stride;
    const std::uint8_t* des = in.desired.data + static_cast<std::ptrdiff_t>(v) * in.desired.stride;
    for (int c0 = u_begin; c0 < u_end; c0 += kChunk) {
      const int c1 = std::min(c0 + kChunk, u_end);
      int u = c0;
      for (; u + lanes <= c1; u += lanes) {
        const auto e = hn::Sub(hn::PromoteTo(d16, hn::LoadU(d8, cur + u)), hn::PromoteTo(d16, hn::LoadU(d8, des + u)));
        hn::Store(hn::BitCast(du16, hn::Add(e, offset)), du16, index + (u - c0));
      }
      for (; u < c1; ++u) index[u - c0] = static_cast<std::uint16_t>(cur[u] - des[u] + 255);
      int j = 0;
      for (; j + kHistogramCopies <= c1 - c0; j += kHistogramCopies)
        for (int k = 0; k < kHistogramCopies; ++k) ++copies[k][index[j + k]];
      for (; j < c1 - c0; ++j) ++copies[j & (kHistogramCopies - 1)][index[j]];
    }
  }
  for (int c = 0; c < kHistogramCopies; ++c)
    for (int i = 0; i < kErrorLevels; ++i) out->count[i] += copies[c][i];
  out->pixel_count = static_cast<long>(photometricPixelCount(in));
}

// The counts that check a guessed median m and MAD a (photometric_pass.hpp)
// in 8-bit lanes. Each count is #(e <= t) for one of six thresholds t
// (e < m is e <= m - 1, and |e - m| <= a is m - a <= e <= m + a), taken from
// z = 128 + e clamped to [0, 255], which keeps e <= t for every t in
// [-128, 126]. A guess whose thresholds leave that range (a median or MAD of
// more than a hundred grey levels) takes the scalar reference. Lanes count
// in 8 bits (a true lane of a mask vector is -1), widened every kCountBlocks
// vectors.
void ScaleCountsTarget(const PhotometricPassInput& in, int median, int mad, TukeyScaleCounts* out) {
  *out = TukeyScaleCounts{};
  out->median = median;
  out->mad = mad;
  const int u_begin = in.border, u_end = in.current.width - in.border;
  if (u_end <= u_begin || in.current.height - 2 * in.border <= 0) return;
  const hn::ScalableTag<std::uint8_t> d8;
  const hn::Repartition<std::uint64_t, decltype(d8)> d64;
  const int lanes = static_cast<int>(hn::Lanes(d8));
  constexpr int kThresholds = 6;
  const int t[kThresholds] = {median - 1, median, median + mad, median - mad - 1, median + mad - 1, median - mad};
  if (u_end - u_begin < lanes || mad < 0 || *std::min_element(t, t + kThresholds) < -128 ||
      *std::max_element(t, t + kThresholds) > 126) {
    photometricScaleCountsScalar(in, median, mad, out);
    return;
  }
  using V = hn::Vec<decltype(d8)>;
  V bound[kThresholds];
  for (int k = 0; k < kThresholds; ++k) bound[k] = hn::Set(d8, static_cast<std::uint8_t>(t[k] + 129));
  const V mid = hn::Set(d8, 128);
  V count[kThresholds];
  hn::Vec<decltype(d64)> total[kThresholds];
  for (int k = 0; k < kThresholds; ++k) {
    count[k] = hn::Zero(d8);
    total[k] = hn::Zero(d64);
  }
  constexpr int kCountBlocks = 255;  // an 8-bit lane's most
  int blocks = 0;
  auto visit = [&](const std::uint8_t* cur, const std::uint8_t* des, auto keep) {
    const V c = hn::LoadU(d8, cur), d = hn::LoadU(d8, des);
    // One of p = max(e, 0), q = max(-e, 0) is zero: z = (128 - q) or (128 + p), saturated.
    const V z = hn::SaturatedAdd(hn::SaturatedSub(mid, hn::SaturatedSub(d, c)), hn::SaturatedSub(c, d));
    for (int k = 0; k < kThresholds; ++k) {
      const auto le = keep(hn::Lt(z, bound[k]));  // z <= t + 128
      count[k] = hn::Sub(count[k], hn::VecFromMask(d8, le));
    }
    if (++blocks == kCountBlocks) {
      for (int k = 0; k < kThresholds; ++k) {
        total[k] = hn::Add(total[k], hn::SumsOf8(count[k]));
        count[k] = hn::Zero(d8);
      }
      blocks = 0;
    }
  };
  for (int v = in.border; v < in.current.height - in.border; ++v) {
    const std::uint8_t* cur = in.current.data + static_cast<std::ptrdiff_t>(v) * in.current.stride;
    const std::uint8_t* des = in.desired.data + static_cast<std::ptrdiff_t>(v) * in.desired.stride;
    int u = u_begin;
    for (; u + lanes <= u_end; u += lanes) visit(cur + u, des + u, [](auto m) { return m; });
    // The last block shifted back to end at u_end, its first lanes counted.
    if (u < u_end) {
      const auto keep = hn::Not(hn::FirstN(d8, static_cast<std::size_t>(u - (u_end - lanes))));
      visit(cur + u_end - lanes, des + u_end - lanes, [&](auto m) { return hn::And(keep, m); });
    }
  }
  long at_most[kThresholds];  // #(e <= t)
  for (int k = 0; k < kThresholds; ++k)
    at_most[k] = static_cast<long>(hn::GetLane(hn::SumOfLanes(d64, hn::Add(total[k], hn::SumsOf8(count[k])))));
  out->below_median = at_most[0];
  out->up_to_median = at_most[1];
  out->up_to_mad = at_most[2] - at_most[3];
  out->below_mad = mad == 0 ? 0 : at_most[4] - at_most[5];
  out->pixel_count = static_cast<long>(photometricPixelCount(in));
}

}  // namespace histvs::kernels::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace histvs::kernels {

HWY_EXPORT(PhotometricPassTarget);
HWY_EXPORT(RobustPhotometricPassTarget);
HWY_EXPORT(ErrorHistogramTarget);
HWY_EXPORT(ScaleCountsTarget);

std::size_t photometricScratchFloats(const PhotometricPassInput&) { return 0; }

void photometricPass(const PhotometricPassInput& in, PhotometricNormalEquations* out, float*) {
  HWY_DYNAMIC_DISPATCH(PhotometricPassTarget)(in, out);
}

void photometricErrorHistogram(const PhotometricPassInput& in, PhotometricErrorHistogram* out) {
  HWY_DYNAMIC_DISPATCH(ErrorHistogramTarget)(in, out);
}

void photometricScaleCounts(const PhotometricPassInput& in, int median, int mad, TukeyScaleCounts* out) {
  HWY_DYNAMIC_DISPATCH(ScaleCountsTarget)(in, median, mad, out);
}

void robustPhotometricPass(const PhotometricPassInput& in, const TukeyScale& scale, PhotometricNormalEquations* out,
                           float*) {
  HWY_DYNAMIC_DISPATCH(RobustPhotometricPassTarget)(in, scale, out);
}

}  // namespace histvs::kernels
#endif  // HWY_ONCE
