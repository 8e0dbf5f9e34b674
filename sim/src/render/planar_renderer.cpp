#include "histvs_sim/render/planar_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <optional>
#include <vector>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

#include "histvs/error.hpp"
#include "histvs/parallel.hpp"
#include "histvs_sim/render/texture.hpp"
#include "planar_shading.hpp"

namespace histvs::sim {

void PlanarScene::validate() const {
  if (texture.empty()) detail::fail("The scene's texture is empty.");
  if (texture.type() != CV_8UC1) detail::fail("The scene's texture must be 8-bit grey (CV_8UC1), got type ", texture.type(), ".");
  if (isColour())
    for (const cv::Mat& c : colour)
      if (c.type() != CV_8UC1 || c.size() != texture.size())
        detail::fail("The scene's colour planes must be three 8-bit planes of the texture's size (", texture.cols,
                     " x ", texture.rows, "), got one of ", c.cols, " x ", c.rows, " and type ", c.type(), ".");
  if (!(std::isfinite(width_m) && width_m > 0)) detail::fail("Plane width must be finite and positive, got ", width_m, " m.");
  if (!(std::isfinite(height_m) && height_m > 0)) detail::fail("Plane height must be finite and positive, got ", height_m, " m.");
}

void RenderOptions::validate() const {
  if (supersampling < 1 || supersampling > 16) detail::fail("Supersampling must be in 1..16, got ", supersampling, ".");
  if (background < 0 || background > 255) detail::fail("Background grey level must be in 0..255, got ", background, ".");
  if (threads < 1 || threads > 256) detail::fail("Renderer threads must be in 1..256, got ", threads, ".");
}

namespace {

// Rays within this of parallel to the plane (|n.d| with d = (x, y, 1)) see
// it edge-on and get no texture.
constexpr double kEdgeOn = 1e-12;

// The plane-to-image map as a homography. For the ray d = (x, y, 1) through
// an image point, with plane normal n and origin o in the camera frame, the
// ray meets the plane at depth Z = (n.o) / D, D = n.d, and the texture
// coordinates (texel centres at integers) are tu = A / D, tv = B / D with A,
// B, D linear in d, hence affine in (u, v): along an image row each is
// f0 + f1 u, so a sample costs three multiply-adds and one reciprocal
// instead of two 3 x 3 products and a division. All of it stays in double:
// the images then match the direct per-ray evaluation to the last grey level
// in practice, which the closed-loop tests, sensitive to single grey levels,
// rely on.
struct Homography {
  Eigen::Vector3d a, b, n;  // A = a.d, B = b.d, D = n.d
  double no;                // n.o: depth numerator, its sign says which side of the plane the camera is on
  double umax, vmax;        // texture coordinates inside the rectangle: [-0.5, umax] x [-0.5, vmax]
};

Homography homography(const PlanarScene& scene, const Pose& cMo) {
  // The object-frame point is X = R^T (Z d - o): X.x = Z (r0.d) - (R^T o).x
  // with r0 the first column of R, and tu = (X.x + w / 2) sx - 1/2.
  const Eigen::Matrix3d R = cMo.linear();
  const Eigen::Vector3d o = cMo.translation();
  const Eigen::Vector3d Rto = R.transpose() * o;
  const double sx = scene.texture.cols / scene.width_m, sy = scene.texture.rows / scene.height_m;
  Homography h;
  h.n = R.col(2);
  h.no = h.n.dot(o);
  h.a = h.no * sx * R.col(0) + ((0.5 * scene.width_m - Rto.x()) * sx - 0.5) * h.n;
  h.b = h.no * sy * R.col(1) + ((0.5 * scene.height_m - Rto.y()) * sy - 0.5) * h.n;
  h.umax = scene.texture.cols - 0.5;
  h.vmax = scene.texture.rows - 0.5;
  return h;
}

struct Affine {
  double f0, f1;  // f(m) = f0 + f1 m
  double at(double m) const { return f0 + f1 * m; }
};

// Bilinear sampling with texel centres at integer coordinates, clamped at the
// texture's edges. The second tap's offsets are 0 on a one-texel-wide or
// -high texture so that it never reads outside.
struct Sampler {
  const std::uint8_t* data;
  std::size_t step;
  int cols, rows;
  int du, dv;  // offset of the second tap: 1 and step, or 0 on a degenerate axis

  explicit Sampler(const cv::Mat& t)
      : data(t.data),
        step(t.step[0]),
        cols(t.cols),
        rows(t.rows),
        du(t.cols > 1 ? 1 : 0),
        dv(t.rows > 1 ? static_cast<int>(t.step[0]) : 0) {}

  double operator()(double tu, double tv) const {
    tu = std::clamp(tu, 0.0, cols - 1.0);
    tv = std::clamp(tv, 0.0, rows - 1.0);
    const int u0 = std::min(static_cast<int>(tu), cols - 1 - du), v0 = std::min(static_cast<int>(tv), rows - 1 - (dv != 0));
    const double a = tu - u0, b = tv - v0;
    const std::uint8_t* p = data + v0 * step + u0;
    const double top = p[0] + a * (p[du] - p[0]);
    const double bottom = p[dv] + a * (p[dv + du] - p[dv]);
    return top + b * (bottom - top);
  }
};

// Samples m in [first, last) of a line on which A, B, D are affine in m,
// each the bilinear sample at (A / D, B / D) at depth n.o / D.
struct RunInput {
  Affine A, B, D;
  double no;
  int first, last;
};

// Where a run's samples go: for pixels (kPixels) the depth and the 8-bit
// grey level, else the unrounded grey level of supersamples.
struct RunOutput {
  float* depth;
  std::uint8_t* image;
  double* grey;
};

template <bool kPixels>
void sampleRunScalar(const RunInput& in, const Sampler& tex, const RunOutput& out) {
  for (int m = in.first; m < in.last; ++m) {
    const double r = 1.0 / in.D.at(m);
    const double g = tex(in.A.at(m) * r, in.B.at(m) * r);
    if constexpr (kPixels) {
      out.depth[m] = static_cast<float>(in.no * r);
      // Grey levels lie in [0, 255]: adding 1/2 and truncating is lround.
      out.image[m] = static_cast<std::uint8_t>(g + 0.5);
    } else {
      out.grey[m] = g;
    }
  }
}

#if defined(__x86_64__) && defined(__GNUC__)
// Four samples at a time with AVX2 gathers, the same arithmetic as the scalar
// path up to fused multiply-adds. A 32-bit gather at the top-left texel
// brings both top taps (bytes 0 and 1); one ending at the bottom-right texel
// brings both bottom taps (bytes 2 and 3). Both stay inside the texture when
// it has at least 2 x 2 texels and 32-bit offsets reach all of it, which
// sampleRun checks.
template <bool kPixels>
__attribute__((target("avx2,fma"))) void sampleRunAvx2(const RunInput& in, const Sampler& tex, const RunOutput& out) {
  const __m256d a0 = _mm256_set1_pd(in.A.f0), a1 = _mm256_set1_pd(in.A.f1);
  const __m256d b0 = _mm256_set1_pd(in.B.f0), b1 = _mm256_set1_pd(in.B.f1);
  const __m256d d0 = _mm256_set1_pd(in.D.f0), d1 = _mm256_set1_pd(in.D.f1);
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0), half = _mm256_set1_pd(0.5);
  const __m256d no = _mm256_set1_pd(in.no);
  const __m256d umax = _mm256_set1_pd(tex.cols - 1.0), vmax = _mm256_set1_pd(tex.rows - 1.0);
  const __m128i u0max = _mm_set1_epi32(tex.cols - 2), v0max = _mm_set1_epi32(tex.rows - 2);
  const __m128i step = _mm_set1_epi32(static_cast<int>(tex.step)), byte = _mm_set1_epi32(0xff);
  const int* top_base = reinterpret_cast<const int*>(tex.data);
  const int* bottom_base = reinterpret_cast<const int*>(tex.data + tex.step - 2);
  int m = in.first;
  __m256d mm = _mm256_add_pd(_mm256_set1_pd(m), _mm256_setr_pd(0, 1, 2, 3));
  for (; m + 4 <= in.last; m += 4, mm = _mm256_add_pd(mm, _mm256_set1_pd(4))) {
    const __m256d r = _mm256_div_pd(one, _mm256_fmadd_pd(d1, mm, d0));
    const __m256d tu = _mm256_min_pd(_mm256_max_pd(_mm256_mul_pd(_mm256_fmadd_pd(a1, mm, a0), r), zero), umax);
    const __m256d tv = _mm256_min_pd(_mm256_max_pd(_mm256_mul_pd(_mm256_fmadd_pd(b1, mm, b0), r), zero), vmax);
    const __m128i iu = _mm_min_epi32(_mm256_cvttpd_epi32(tu), u0max);
    const __m128i iv = _mm_min_epi32(_mm256_cvttpd_epi32(tv), v0max);
    const __m256d fa = _mm256_sub_pd(tu, _mm256_cvtepi32_pd(iu)), fb = _mm256_sub_pd(tv, _mm256_cvtepi32_pd(iv));
    const __m128i offset = _mm_add_epi32(_mm_mullo_epi32(iv, step), iu);
    const __m128i top = _mm_i32gather_epi32(top_base, offset, 1);
    const __m128i bottom = _mm_i32gather_epi32(bottom_base, offset, 1);
    const __m256d p00 = _mm256_cvtepi32_pd(_mm_and_si128(top, byte));
    const __m256d p01 = _mm256_cvtepi32_pd(_mm_and_si128(_mm_srli_epi32(top, 8), byte));
    const __m256d p10 = _mm256_cvtepi32_pd(_mm_and_si128(_mm_srli_epi32(bottom, 16), byte));
    const __m256d p11 = _mm256_cvtepi32_pd(_mm_srli_epi32(bottom, 24));
    const __m256d t = _mm256_fmadd_pd(fa, _mm256_sub_pd(p01, p00), p00);
    const __m256d bt = _mm256_fmadd_pd(fa, _mm256_sub_pd(p11, p10), p10);
    const __m256d g = _mm256_fmadd_pd(fb, _mm256_sub_pd(bt, t), t);
    if constexpr (kPixels) {
      _mm_storeu_ps(out.depth + m, _mm256_cvtpd_ps(_mm256_mul_pd(no, r)));
      const __m128i g32 = _mm256_cvttpd_epi32(_mm256_add_pd(g, half));
      const __m128i g8 = _mm_packus_epi16(_mm_packus_epi32(g32, g32), _mm_setzero_si128());
      const int four = _mm_cvtsi128_si32(g8);
      std::memcpy(out.image + m, &four, 4);
    } else {
      _mm256_storeu_pd(out.grey + m, g);
    }
  }
  sampleRunScalar<kPixels>({in.A, in.B, in.D, in.no, m, in.last}, tex, out);
}

// Eight samples at a time with AVX-512, lane for lane the arithmetic of
// sampleRunAvx2, so that both give the same images bit for bit. The taps
// are the same 32-bit words too; where the eight samples read one or two
// texture rows and a span of at most kSpan texels (true of most of a view
// that is not minified or rotated far about the optical axis: along an image
// row the texture coordinates are monotonic, so the first and last samples
// bound the span), 32-byte loads and byte permutes fetch them instead of the
// gathers.
// GCC 12's AVX-512 intrinsics start some results from deliberately undefined
// vectors, which its -Wmaybe-uninitialized reports inside its own headers.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
// Per 32-bit lane, the 4 bytes from p + (lane's byte index in `bytes`).
__attribute__((target("avx512f,avx512vl,avx512bw,avx512dq,avx512vbmi,avx2,fma"))) inline __m256i textureWords(
    __m256i bytes, const std::uint8_t* p) {
  return _mm256_permutexvar_epi8(bytes, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)));
}

template <bool kPixels>
__attribute__((target("avx512f,avx512vl,avx512bw,avx512dq,avx512vbmi,avx2,fma"))) void sampleRunAvx512(
    const RunInput& in, const Sampler& tex, const RunOutput& out) {
  constexpr int kSpan = 28;  // + 4 bytes per word: inside the 32 loaded
  const __m512d a0 = _mm512_set1_pd(in.A.f0), a1 = _mm512_set1_pd(in.A.f1);
  const __m512d b0 = _mm512_set1_pd(in.B.f0), b1 = _mm512_set1_pd(in.B.f1);
  const __m512d d0 = _mm512_set1_pd(in.D.f0), d1 = _mm512_set1_pd(in.D.f1);
  const __m512d zero = _mm512_setzero_pd(), one = _mm512_set1_pd(1.0), half = _mm512_set1_pd(0.5);
  const __m512d no = _mm512_set1_pd(in.no);
  const __m512d umax = _mm512_set1_pd(tex.cols - 1.0), vmax = _mm512_set1_pd(tex.rows - 1.0);
  const __m256i u0max = _mm256_set1_epi32(tex.cols - 2), v0max = _mm256_set1_epi32(tex.rows - 2);
  const __m256i step = _mm256_set1_epi32(static_cast<int>(tex.step)), byte = _mm256_set1_epi32(0xff);
  const __m256i spread = _mm256_set1_epi32(0x01010101), word = _mm256_set1_epi32(0x03020100);
  const int* top_base = reinterpret_cast<const int*>(tex.data);
  const int* bottom_base = reinterpret_cast<const int*>(tex.data + tex.step - 2);
  float* const depth = out.depth;
  std::uint8_t* const image = out.image;
  double* const grey = out.grey;
  const int last = in.last;
  int m = in.first;
  __m512d mm = _mm512_add_pd(_mm512_set1_pd(m), _mm512_setr_pd(0, 1, 2, 3, 4, 5, 6, 7));
  for (; m + 8 <= last; m += 8, mm = _mm512_add_pd(mm, _mm512_set1_pd(8))) {
    const __m512d r = _mm512_div_pd(one, _mm512_fmadd_pd(d1, mm, d0));
    const __m512d tu = _mm512_min_pd(_mm512_max_pd(_mm512_mul_pd(_mm512_fmadd_pd(a1, mm, a0), r), zero), umax);
    const __m512d tv = _mm512_min_pd(_mm512_max_pd(_mm512_mul_pd(_mm512_fmadd_pd(b1, mm, b0), r), zero), vmax);
    const __m256i iu = _mm256_min_epi32(_mm512_cvttpd_epi32(tu), u0max);
    const __m256i iv = _mm256_min_epi32(_mm512_cvttpd_epi32(tv), v0max);
    const __m512d fa = _mm512_sub_pd(tu, _mm512_cvtepi32_pd(iu)), fb = _mm512_sub_pd(tv, _mm512_cvtepi32_pd(iv));
    __m256i top, bottom;
    const int u_first = _mm256_extract_epi32(iu, 0), u_last = _mm256_extract_epi32(iu, 7);
    const int v_first = _mm256_extract_epi32(iv, 0), v_last = _mm256_extract_epi32(iv, 7);
    const int base = std::min(u_first, u_last), v_low = std::min(v_first, v_last);
    // The bottom word starts 2 texels left of its sample, so its 32 bytes
    // end at base + 30, which must stay inside the texture's last row. The
    // samples may straddle two texture rows: those of the upper one read
    // rows v_low + 1 and v_low + 2 (v_low + 2 <= rows - 1 as iv <= rows - 2).
    if (std::abs(v_last - v_first) <= 1 && std::abs(u_last - u_first) <= kSpan && base + 30 <= tex.cols) {
      const std::uint8_t* row = tex.data + static_cast<std::size_t>(v_low) * tex.step + base;
      const __m256i bytes =
          _mm256_add_epi32(_mm256_mullo_epi32(_mm256_sub_epi32(iu, _mm256_set1_epi32(base)), spread), word);
      top = textureWords(bytes, row);
      bottom = textureWords(bytes, row + tex.step - 2);
      if (v_first != v_last) {
        const __mmask8 upper = _mm256_cmpgt_epi32_mask(iv, _mm256_set1_epi32(v_low));
        top = _mm256_mask_blend_epi32(upper, top, textureWords(bytes, row + tex.step));
        bottom = _mm256_mask_blend_epi32(upper, bottom, textureWords(bytes, row + 2 * tex.step - 2));
      }
    } else {
      const __m256i offset = _mm256_add_epi32(_mm256_mullo_epi32(iv, step), iu);
      top = _mm256_i32gather_epi32(top_base, offset, 1);
      bottom = _mm256_i32gather_epi32(bottom_base, offset, 1);
    }
    const __m512d p00 = _mm512_cvtepi32_pd(_mm256_and_si256(top, byte));
    const __m512d p01 = _mm512_cvtepi32_pd(_mm256_and_si256(_mm256_srli_epi32(top, 8), byte));
    const __m512d p10 = _mm512_cvtepi32_pd(_mm256_and_si256(_mm256_srli_epi32(bottom, 16), byte));
    const __m512d p11 = _mm512_cvtepi32_pd(_mm256_srli_epi32(bottom, 24));
    const __m512d t = _mm512_fmadd_pd(fa, _mm512_sub_pd(p01, p00), p00);
    const __m512d bt = _mm512_fmadd_pd(fa, _mm512_sub_pd(p11, p10), p10);
    const __m512d g = _mm512_fmadd_pd(fb, _mm512_sub_pd(bt, t), t);
    if constexpr (kPixels) {
      _mm256_storeu_ps(depth + m, _mm512_cvtpd_ps(_mm512_mul_pd(no, r)));
      // g + 1/2 lies in [0, 256): the int32 to int8 narrowing keeps it.
      const __m256i g32 = _mm512_cvttpd_epi32(_mm512_add_pd(g, half));
      _mm_storel_epi64(reinterpret_cast<__m128i*>(image + m), _mm256_cvtepi32_epi8(g32));
    } else {
      _mm512_storeu_pd(grey + m, g);
    }
  }
  sampleRunAvx2<kPixels>({in.A, in.B, in.D, in.no, m, in.last}, tex, out);
}
#pragma GCC diagnostic pop
#endif

template <bool kPixels>
void sampleRun(const RunInput& in, const Sampler& tex, const RunOutput& out) {
#if defined(__x86_64__) && defined(__GNUC__)
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  static const bool avx512 = avx2 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                             __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq") &&
                             __builtin_cpu_supports("avx512vbmi");
  if (avx2 && tex.cols >= 2 && tex.rows >= 2 && static_cast<double>(tex.rows) * tex.step < 2147483647.0)
    return avx512 ? sampleRunAvx512<kPixels>(in, tex, out) : sampleRunAvx2<kPixels>(in, tex, out);
#endif
  sampleRunScalar<kPixels>(in, tex, out);
}

// One line of n samples at image points (u_m, v) with u_m = u_first + m du.
// Finds the samples that see the texture, a contiguous run [first, last)
// since each condition is a half-line in m, and samples it into `out`. The run is solved for analytically, then its ends
// are settled with the per-sample test so that rounding in the solution
// cannot move a sample across the rectangle's edge.
struct Run {
  int first, last;
};

template <bool kPixels>
Run scanline(const Homography& h, const CameraParameters& cam, const Sampler& tex, double v, double u_first, double du,
             int n, const RunOutput& out) {
  if (!(h.no != 0) || !std::isfinite(h.no)) return {0, 0};
  const double y = (v - cam.v0) / cam.py;
  auto line = [&](const Eigen::Vector3d& f) {
    const double fx = f.x() / cam.px;
    return Affine{fx * (u_first - cam.u0) + f.y() * y + f.z(), fx * du};
  };
  const Affine A = line(h.a), B = line(h.b), D = line(h.n);
  // Multiplying by the sign of n.o makes D positive where Z = n.o / D > 0.
  const double s = h.no > 0 ? 1.0 : -1.0;

  auto inside = [&](int m) {
    const double d = D.at(m);
    if (!(s * d >= kEdgeOn)) return false;
    const double tu = A.at(m) / d, tv = B.at(m) / d;
    return tu >= -0.5 && tu <= h.umax && tv >= -0.5 && tv <= h.vmax;
  };

  // g0 + g1 m >= 0 for each condition, multiplied through by s D > 0.
  double lo = 0, hi = n - 1;
  auto require = [&](double g0, double g1) {
    if (g1 > 0)
      lo = std::max(lo, -g0 / g1);
    else if (g1 < 0)
      hi = std::min(hi, -g0 / g1);
    else if (!(g0 >= 0))
      hi = -1;
  };
  require(s * D.f0 - kEdgeOn, s * D.f1);
  require(s * (A.f0 + 0.5 * D.f0), s * (A.f1 + 0.5 * D.f1));
  require(s * (h.umax * D.f0 - A.f0), s * (h.umax * D.f1 - A.f1));
  require(s * (B.f0 + 0.5 * D.f0), s * (B.f1 + 0.5 * D.f1));
  require(s * (h.vmax * D.f0 - B.f0), s * (h.vmax * D.f1 - B.f1));
  // An empty solution leaves first == last near where the run would be, so
  // that the settling below still finds a sample grazing an edge or corner.
  const int first0 = static_cast<int>(std::ceil(std::min(lo, double(n))));
  int first = first0, last = std::max(first0, static_cast<int>(std::floor(std::max(hi, -1.0))) + 1);
  while (first < last && !inside(first)) ++first;
  while (last > first && !inside(last - 1)) --last;
  while (first > 0 && inside(first - 1)) --first;
  while (last < n && inside(last)) ++last;

  sampleRun<kPixels>({A, B, D, h.no, first, last}, tex, out);
  return {first, last};
}

Lit litFrame(const Illumination& il, const Homography& h, const Pose& cMo) {
  Lit l;
  l.light = resolveLight(*il.light, Pose::Identity(), cMo);
  l.material = il.material.value_or(Material{});
  l.normal = h.no > 0 ? Eigen::Vector3d(-h.n) : h.n;
  if (il.shadow) {
    l.disc = true;
    l.disc_centre = cMo * il.shadow->centre;
    l.disc_normal = cMo.linear() * il.shadow->normal.normalized();
    l.disc_radius = il.shadow->radius_m;
  }
  return l;
}

inline std::uint8_t toGrey(double g) { return static_cast<std::uint8_t>(std::lround(std::clamp(g, 0.0, 255.0))); }

// One 8-bit texture seen through the homography into `image`, with the
// depth and the uncovered count of the pixel centres.
// `lit` null: the albedo, as without a light.
void renderTexture(const cv::Mat& texture, const Homography& h, const CameraParameters& cam, int width, int height,
                   const RenderOptions& options, const Lit* lit, cv::Mat& image, cv::Mat& depth, long& uncovered) {
  image.create(height, width, CV_8UC1);
  depth.create(height, width, CV_32FC1);
  const Sampler tex(texture);
  const int k = options.supersampling;
  const auto background = static_cast<std::uint8_t>(options.background);
  // Rows [v0, v1); returns how many of their pixels see no texture. Every
  // pixel depends on its own ray only, so any split of the rows gives the
  // same image.
  auto rows = [&](int v0, int v1) {
    // The grey levels of a line of supersamples.
    std::vector<double> grey(k > 1 || lit ? static_cast<std::size_t>(width) * k : 0);
    // k x k supersampling: per pixel, the background k^2 times plus, for each
    // sample that sees the texture, its grey minus the background.
    std::vector<double> acc(k > 1 ? width : 0);
    long missed = 0;
    for (int v = v0; v < v1; ++v) {
      std::uint8_t* irow = image.ptr<std::uint8_t>(v);
      float* drow = depth.ptr<float>(v);
      // The pixel centres: depth, coverage, and the grey level when k = 1
      // (with k > 1 it is overwritten below: 1 / k^2 more work for one code path).
      const Run run = scanline<true>(h, cam, tex, v, 0.0, 1.0, width, {drow, irow, nullptr});
      std::fill(drow, drow + run.first, 0.0f);
      std::fill(drow + run.last, drow + width, 0.0f);
      missed += width - (run.last - run.first);
      if (k == 1) {
        std::fill(irow, irow + run.first, background);
        std::fill(irow + run.last, irow + width, background);
        if (lit) {
          // The albedo unrounded, then shaded: one more pass over the run.
          scanline<false>(h, cam, tex, v, 0.0, 1.0, width, {nullptr, nullptr, grey.data()});
          shadeRun(*lit, h.n, h.no, cam, v, 0.0, 1.0, run.first, run.last, grey.data());
          for (int m = run.first; m < run.last; ++m) irow[m] = toGrey(grey[m]);
        }
        continue;
      }
      std::fill(acc.begin(), acc.end(), static_cast<double>(k * k * options.background));
      // Sample (i, j) of pixel (u, v) is at (u + (i + 1/2) / k - 1/2, v + (j + 1/2) / k - 1/2):
      // sample m = k u + i of a sample row sits at m / k + (1/2) / k - 1/2.
      for (int j = 0; j < k; ++j) {
        const double vj = v + (j + 0.5) / k - 0.5;
        const Run sub = scanline<false>(h, cam, tex, vj, 0.5 / k - 0.5, 1.0 / k, width * k, {nullptr, nullptr, grey.data()});
        if (lit) shadeRun(*lit, h.n, h.no, cam, vj, 0.5 / k - 0.5, 1.0 / k, sub.first, sub.last, grey.data());
        for (int m = sub.first; m < sub.last; ++m) acc[m / k] += grey[m] - options.background;
      }
      for (int u = 0; u < width; ++u) irow[u] = toGrey(acc[u] / (k * k));
    }
    return missed;
  };
  if (options.threads == 1 || height < 2) {
    uncovered = rows(0, height);
    return;
  }
  // Two strips per thread balance rows that see more or less of the plane.
  const int strips = std::min(height, 2 * options.threads);
  std::vector<long> missed(static_cast<std::size_t>(strips), 0);
  parallelFor(options.threads, strips, [&](int s) {
    missed[static_cast<std::size_t>(s)] = rows(height * s / strips, height * (s + 1) / strips);
  });
  uncovered = 0;
  for (long m : missed) uncovered += m;
}

}  // namespace

void renderPlanar(const PlanarScene& scene, const Pose& cMo, const CameraParameters& cam, int width, int height,
                  const RenderOptions& options, Rendering& out) {
  renderPlanar(scene, cMo, cam, width, height, options, Illumination{}, out);
}

void renderPlanar(const PlanarScene& scene, const Pose& cMo, const CameraParameters& cam, int width, int height,
                  const RenderOptions& options, const Illumination& illumination, Rendering& out) {
  illumination.validate();
  scene.validate();
  cam.validate();
  options.validate();
  if (width <= 0 || height <= 0) detail::fail("Image size must be positive, got ", width, " x ", height, ".");
  if (!cMo.matrix().allFinite()) detail::fail("The camera pose is not finite.");
  const Homography h = homography(scene, cMo);
  std::optional<Lit> lit;
  if (illumination.light) lit = litFrame(illumination, h, cMo);
  const Lit* l = lit ? &*lit : nullptr;
  if (!scene.isColour()) {
    for (cv::Mat& c : out.colour) c.release();
    renderTexture(scene.texture, h, cam, width, height, options, l, out.image, out.depth, out.uncovered);
    return;
  }
  // Each plane is drawn as a grey texture is; the depth and coverage of
  // the pixel centres are the same for all three.
  for (std::size_t c = 0; c < 3; ++c)
    renderTexture(scene.colour[c], h, cam, width, height, options, l, out.colour[c], out.depth, out.uncovered);
  lumaOf(out.colour, out.image);
}

PlanarRenderer::PlanarRenderer(PlanarScene scene, RenderOptions options)
    : scene_(std::move(scene)), options_(options) {
  scene_.validate();
  options_.validate();
}

void PlanarRenderer::render(const Pose& cMo, const CameraParameters& camera, int width, int height, Rendering& out) {
  renderPlanar(scene_, cMo, camera, width, height, options_, illumination_, out);
}

void PlanarRenderer::setIllumination(const Illumination& illumination) {
  illumination.validate();
  illumination_ = illumination;
}

std::string PlanarRenderer::describe() const {
  return "planar: " + std::to_string(scene_.width_m) + " x " + std::to_string(scene_.height_m) + " m plane, " +
         std::to_string(scene_.texture.cols) + " x " + std::to_string(scene_.texture.rows) + " texture, " +
         std::to_string(options_.supersampling) + "x" + std::to_string(options_.supersampling) + " samples";
}

}  // namespace histvs::sim
