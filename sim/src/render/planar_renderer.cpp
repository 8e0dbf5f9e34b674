#include "histvs_sim/render/planar_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "histvs/error.hpp"
#include "histvs/parallel.hpp"
#include "histvs_kernels/texture_sampling.hpp"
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

// Where a line's samples go: for pixels (kPixels) the depth and the 8-bit
// grey level, else the unrounded grey level of supersamples.
struct RunOutput {
  float* depth;
  std::uint8_t* image;
  double* grey;
};

// Samples m in [first, last) of a line on which A, B, D are affine in m,
// each the bilinear sample at (A / D, B / D) at depth n.o / D: the kernels'
// texture sampling (vectorised, dispatched per target).
template <bool kPixels>
void sampleRun(const Affine& A, const Affine& B, const Affine& D, double no, int first, int last,
               const kernels::TextureView& tex, const RunOutput& out) {
  const kernels::TextureLine line{A.f0, A.f1, B.f0, B.f1, D.f0, D.f1, no, first, last};
  if constexpr (kPixels)
    kernels::sampleTexturePixels(tex, line, {out.depth, out.image});
  else
    kernels::sampleTextureGrey(tex, line, out.grey);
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
Run scanline(const Homography& h, const CameraParameters& cam, const kernels::TextureView& tex, double v, double u_first, double du,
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

  sampleRun<kPixels>(A, B, D, h.no, first, last, tex, out);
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
  const kernels::TextureView tex{texture.data, texture.step[0], texture.cols, texture.rows};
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
