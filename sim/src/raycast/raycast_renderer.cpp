#include "histvs_sim/raycast/raycast_renderer.hpp"

#include <tbb/info.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

#include "exact_hit.hpp"
#include "histvs/error.hpp"
#include "histvs/parallel.hpp"
#include "histvs_sim/render/texture.hpp"
#include "raycast_scene_impl.hpp"
#include "texture_mapping.hpp"

namespace histvs::sim {

void RaycastOptions::validate() const {
  if (supersampling < 1 || supersampling > 16) detail::fail("Supersampling must be in 1..16, got ", supersampling, ".");
  if (background < 0 || background > 255) detail::fail("Background grey level must be in 0..255, got ", background, ".");
  if (threads < 0 || threads > 256) detail::fail("Render threads must be within 0..256, got ", threads, ".");
}

namespace {

// A tile's pixels share one sub-pixel offset per stream call: 256 rays from
// one origin through neighbouring pixels, the coherent case Embree's stream
// traversal is built for. Tiles are fixed, not derived from the thread
// count, so every pixel's arithmetic is the same on any number of threads.
constexpr int kTile = 16;
constexpr int kTileRays = kTile * kTile;

struct Frame {
  const RaycastScene::Impl& scene;
  const CameraParameters& camera;
  Eigen::Matrix3d world_from_camera;
  Eigen::Vector3d origin;  // camera centre, world frame
  // The point light of this frame in the world frame, in place of the
  // scene's directional one; the material every surface takes, if any; the
  // disc whose shadow falls on the scene, if any (normal unit).
  std::optional<LightAt> point = std::nullopt;
  const Material* material = nullptr;
  std::optional<ShadowDisc> disc = std::nullopt;
};

struct Tile {
  int u0, v0, width, height;
};

// What one ray saw: the surface (null for nothing), its exact hit, its grey
// level and, when colour is rendered, its R, G and B levels.
struct Sample {
  const SurfaceData* surface = nullptr;
  double depth = 0;
  double grey = 0;
  std::array<double, 3> rgb{};
};

// The world normal at the hit on the side the camera sees: the lit or the
// shaded one.
Eigen::Vector3d seenNormal(const SurfaceData& s, const ExactHit& h, const Eigen::Vector3d& dir) {
  Eigen::Vector3d n = s.world_from_surface.linear() * h.n;
  if (n.dot(dir) > 0) n = -n;
  return n;
}

// What the directional light makes of an albedo at the hit: 1 without one.
double lighting(const Frame& f, const Eigen::Vector3d& n) {
  if (!f.scene.light) return 1;
  const DirectionalLight& l = *f.scene.light;
  return l.ambient + (1 - l.ambient) * std::max(0.0, n.dot(l.towards_light));
}

// Shadow rays start this far off the surface along its normal, so that they
// do not meet the surface they leave (Embree's triangles are single
// precision, the hit is exact): far above that error, far below a texel.
double shadowOffset(const Eigen::Vector3d& p) { return 1e-5 * (1 + p.norm()); }

// Which of the n hits see the point light ([cast-shadow]): one occlusion ray
// per hit that faces the light, cast as one stream, then the disc.
void shadows(const Frame& f, unsigned n, const std::array<bool, kTileRays>& hit,
             const std::array<Eigen::Vector3d, kTileRays>& points, const std::array<Eigen::Vector3d, kTileRays>& normals,
             std::array<bool, kTileRays>& lit) {
  std::array<RTCRay, kTileRays> rays;
  std::array<unsigned, kTileRays> index;
  unsigned m = 0;
  const Eigen::Vector3d& light = f.point->position;
  for (unsigned i = 0; i < n; ++i) {
    lit[i] = false;
    if (!hit[i] || !(normals[i].dot(light - points[i]) > 0)) continue;
    if (f.disc && discBlocks(f.disc->centre, f.disc->normal, f.disc->radius_m, points[i], light)) continue;
    const Eigen::Vector3d o = points[i] + shadowOffset(points[i]) * normals[i];
    const Eigen::Vector3d d = light - o;  // t in (0, 1) spans the segment to the light
    RTCRay& r = rays[m];
    r.org_x = static_cast<float>(o.x());
    r.org_y = static_cast<float>(o.y());
    r.org_z = static_cast<float>(o.z());
    r.tnear = 0;
    r.dir_x = static_cast<float>(d.x());
    r.dir_y = static_cast<float>(d.y());
    r.dir_z = static_cast<float>(d.z());
    r.time = 0;
    r.tfar = 1.0f - 1e-6f;
    r.mask = ~0u;
    r.id = m;
    r.flags = 0;
    index[m++] = i;
  }
  if (m == 0) return;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  rtcOccluded1M(f.scene.scene.get(), &context, rays.data(), m, sizeof(RTCRay));
  embree::throwIfError("casting shadow rays");
  // Embree sets tfar to -inf on an occluded ray.
  for (unsigned j = 0; j < m; ++j) lit[index[j]] = rays[j].tfar >= 0;
}

// Casts the rays through (u + du, v + dv) for every pixel of the tile and
// hands each pixel's Sample, in row-major order, to `sink`.
template <class Sink>
void castTile(const Frame& f, const Tile& t, double du, double dv, bool colour, Sink&& sink) {
  std::array<RTCRayHit, kTileRays> rays;
  std::array<Eigen::Vector3d, kTileRays> dirs;
  const CameraParameters& c = f.camera;
  const Eigen::Vector3f org = f.origin.cast<float>();
  unsigned n = 0;
  for (int v = t.v0; v < t.v0 + t.height; ++v)
    for (int u = t.u0; u < t.u0 + t.width; ++u, ++n) {
      // The camera-frame direction has z = 1, so the ray parameter of a hit
      // is its camera-frame depth.
      dirs[n] = f.world_from_camera * Eigen::Vector3d((u + du - c.u0) / c.px, (v + dv - c.v0) / c.py, 1.0);
      RTCRayHit& r = rays[n];
      r.ray.org_x = org.x();
      r.ray.org_y = org.y();
      r.ray.org_z = org.z();
      r.ray.tnear = 0;
      r.ray.dir_x = static_cast<float>(dirs[n].x());
      r.ray.dir_y = static_cast<float>(dirs[n].y());
      r.ray.dir_z = static_cast<float>(dirs[n].z());
      r.ray.time = 0;
      r.ray.tfar = std::numeric_limits<float>::infinity();
      r.ray.mask = ~0u;
      r.ray.id = n;
      r.ray.flags = 0;
      r.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      r.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    }
  ExactRayContext context;
  rtcInitIntersectContext(&context.base);
  context.base.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  context.origin = f.origin;
  context.directions = dirs.data();
  rtcIntersect1M(f.scene.scene.get(), &context.base, rays.data(), n, sizeof(RTCRayHit));
  embree::throwIfError("casting primary rays");
  std::array<ExactHit, kTileRays> hits;
  std::array<bool, kTileRays> hit{};
  std::array<Eigen::Vector3d, kTileRays> points, normals;
  for (unsigned i = 0; i < n; ++i) {
    hit[i] = rays[i].hit.geomID != RTC_INVALID_GEOMETRY_ID;
    if (!hit[i]) continue;
    const SurfaceData& s = f.scene.surfaces[rays[i].hit.geomID];
    exactHit(s, rays[i].hit.primID, f.origin, dirs[i], rays[i].ray.tfar, hits[i]);
    normals[i] = seenNormal(s, hits[i], dirs[i]);
    points[i] = f.origin + hits[i].t * dirs[i];
  }
  std::array<bool, kTileRays> lit;
  if (f.point) shadows(f, n, hit, points, normals, lit);
  for (unsigned i = 0; i < n; ++i) {
    Sample smp;
    if (hit[i]) {
      const SurfaceData& s = f.scene.surfaces[rays[i].hit.geomID];
      const ExactHit& h = hits[i];
      const Shade sh = f.point ? shade(*f.point, f.material ? *f.material : s.material, points[i], normals[i], f.origin,
                                       lit[i])
                               : Shade{lighting(f, normals[i]), 0};
      smp.surface = &s;
      smp.depth = h.t;
      if (colour) {
        for (std::size_t c = 0; c < 3; ++c) smp.rgb[c] = albedo(s, (*s.colour)[c], h) * sh.diffuse + sh.specular;
      } else {
        smp.grey = albedo(s, h) * sh.diffuse + sh.specular;
      }
    }
    sink(i, smp);
  }
}

long renderTile(const Frame& f, const Tile& t, const RaycastOptions& o, RaycastRendering& out) {
  const int k = o.supersampling;
  long uncovered = 0;
  auto centre = [&](unsigned i, const Sample& s) {
    const int u = t.u0 + static_cast<int>(i) % t.width, v = t.v0 + static_cast<int>(i) / t.width;
    out.depth.at<float>(v, u) = s.surface ? static_cast<float>(s.depth) : 0.0f;
    out.object_id.at<std::int32_t>(v, u) = s.surface ? s.surface->id : -1;
    if (!s.surface) ++uncovered;
  };
  // The grey level, or the R, G and B levels, summed over the samples.
  std::array<std::array<double, kTileRays>, 3> acc{};
  // An odd k has a sample at the pixel centre; an even one needs its own ray.
  if (k % 2 == 0) castTile(f, t, 0.0, 0.0, o.colour, centre);
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < k; ++i) {
      const bool is_centre = k % 2 == 1 && i == k / 2 && j == k / 2;
      castTile(f, t, (i + 0.5) / k - 0.5, (j + 0.5) / k - 0.5, o.colour, [&](unsigned p, const Sample& s) {
        if (o.colour) {
          for (std::size_t c = 0; c < 3; ++c) acc[c][p] += s.surface ? s.rgb[c] : o.background;
        } else {
          acc[0][p] += s.surface ? s.grey : o.background;
        }
        if (is_centre) centre(p, s);
      });
    }
  auto store = [&](const std::array<double, kTileRays>& sum, cv::Mat& image) {
    for (int v = 0; v < t.height; ++v) {
      std::uint8_t* row = image.ptr<std::uint8_t>(t.v0 + v);
      for (int u = 0; u < t.width; ++u) {
        const double g = sum[v * t.width + u] / (k * k);
        row[t.u0 + u] = static_cast<std::uint8_t>(std::lround(std::clamp(g, 0.0, 255.0)));
      }
    }
  };
  if (o.colour) {
    for (std::size_t c = 0; c < 3; ++c) store(acc[c], out.colour[c]);
  } else {
    store(acc[0], out.image);
  }
  return uncovered;
}

}  // namespace

void renderRaycast(const RaycastScene& scene, const Pose& cMo, const CameraParameters& camera, int width, int height,
                   const RaycastOptions& options, RaycastRendering& out) {
  renderRaycast(scene, cMo, camera, width, height, options, Illumination{}, out);
}

void renderRaycast(const RaycastScene& scene, const Pose& cMo, const CameraParameters& camera, int width, int height,
                   const RaycastOptions& options, const Illumination& illumination, RaycastRendering& out) {
  illumination.validate();
  camera.validate();
  options.validate();
  if (width <= 0 || height <= 0) detail::fail("Image size must be positive, got ", width, " x ", height, ".");
  if (!cMo.matrix().allFinite()) detail::fail("The camera pose is not finite.");
  out.image.create(height, width, CV_8UC1);
  out.depth.create(height, width, CV_32FC1);
  out.object_id.create(height, width, CV_32SC1);
  for (cv::Mat& c : out.colour) {
    if (options.colour)
      c.create(height, width, CV_8UC1);
    else
      c.release();
  }
  const int k = options.supersampling;
  out.rays = static_cast<long>(width) * height * (k * k + (k % 2 == 0 ? 1 : 0));

  const Pose wMc = cMo.inverse();
  Frame frame{scene.impl(), camera, wMc.linear(), wMc.translation()};
  const std::optional<PointLight>& point = illumination.light ? illumination.light : scene.description().point_light;
  if (point) frame.point = resolveLight(*point, wMc, Pose::Identity());
  if (illumination.material) frame.material = &*illumination.material;
  if (illumination.shadow) {
    frame.disc = illumination.shadow;
    frame.disc->normal.normalize();
  }
  const int tiles_x = (width + kTile - 1) / kTile, tiles_y = (height + kTile - 1) / kTile;
  std::atomic<long> uncovered = 0;
  const int threads = options.threads > 0 ? options.threads : std::clamp(tbb::info::default_concurrency(), 1, 256);
  parallelFor(threads, tiles_x * tiles_y, [&](int i) {
    const int u0 = (i % tiles_x) * kTile, v0 = (i / tiles_x) * kTile;
    uncovered += renderTile(frame, {u0, v0, std::min(kTile, width - u0), std::min(kTile, height - v0)}, options, out);
  });
  out.uncovered = uncovered;
  if (options.colour) lumaOf(out.colour, out.image);
}

RaycastRenderer::RaycastRenderer(std::shared_ptr<const RaycastScene> scene, RaycastOptions options)
    : scene_(std::move(scene)), options_(options) {
  if (!scene_) detail::fail("The ray-cast renderer needs a scene, got none.");
  options_.validate();
}

void RaycastRenderer::render(const Pose& cMo, const CameraParameters& camera, int width, int height, Rendering& out) {
  renderRaycast(*scene_, cMo, camera, width, height, options_, illumination_, last_);
  out.image = last_.image;
  out.colour = last_.colour;
  out.depth = last_.depth;
  out.uncovered = last_.uncovered;
}

void RaycastRenderer::setIllumination(const Illumination& illumination) {
  illumination.validate();
  illumination_ = illumination;
}

std::string RaycastRenderer::describe() const {
  return "raycast: " + std::to_string(scene_->description().surfaces.size()) + " surfaces, " +
         std::to_string(scene_->triangleCount()) + " triangles, " + std::to_string(options_.supersampling) + "x" +
         std::to_string(options_.supersampling) + " samples";
}

}  // namespace histvs::sim
