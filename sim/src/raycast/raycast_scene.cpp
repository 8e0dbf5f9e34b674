#include "histvs_sim/raycast/raycast_scene.hpp"

#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numbers>
#include <string>

#include "exact_hit.hpp"
#include "histvs/error.hpp"
#include "histvs_sim/render/texture.hpp"
#include "obj_mesh.hpp"
#include "raycast_scene_impl.hpp"

namespace histvs::sim {
namespace {

// Surfaces that share a texture share its pixels.
class TextureCache {
 public:
  std::shared_ptr<const cv::Mat> get(const TextureSpec& t) {
    const std::string key = t.kind == TextureKind::image
                                ? "image:" + t.path
                                : "procedural:" + std::to_string(t.seed) + ":" + std::to_string(t.width) + "x" +
                                      std::to_string(t.height);
    auto [it, inserted] = cache_.try_emplace(key);
    if (inserted)
      it->second = std::make_shared<const cv::Mat>(t.kind == TextureKind::image
                                                       ? loadTexture(t.path)
                                                       : proceduralTexture(t.width, t.height, t.seed));
    return it->second;
  }
  // The colour planes of the same texture, of the grey one's size.
  std::shared_ptr<const ColourPlanes> colour(const TextureSpec& t) {
    const std::string file = t.colour_path.empty() ? t.path : t.colour_path;
    const std::string key = t.kind == TextureKind::image
                                ? "image:" + file
                                : "procedural:" + std::to_string(t.seed) + ":" + std::to_string(t.width) + "x" +
                                      std::to_string(t.height);
    auto [it, inserted] = colour_.try_emplace(key);
    if (inserted) {
      it->second = std::make_shared<const ColourPlanes>(t.kind == TextureKind::image
                                                            ? loadColourTexture(file)
                                                            : proceduralColourTexture(t.width, t.height, t.seed));
      const cv::Mat& grey = *get(t);
      if ((*it->second)[0].size() != grey.size())
        detail::fail("The colour texture '", file, "' is ", (*it->second)[0].cols, " x ", (*it->second)[0].rows,
                     " but the grey texture is ", grey.cols, " x ", grey.rows, ".");
    }
    return it->second;
  }

 private:
  std::map<std::string, std::shared_ptr<const cv::Mat>> cache_;
  std::map<std::string, std::shared_ptr<const ColourPlanes>> colour_;
};

struct Triangles {
  std::vector<Eigen::Vector3d> vertices;  // surface frame
  std::vector<std::array<unsigned, 3>> triangles;
};

// The faces of a plane (one face) or a box (six, in the order exact_hit.cpp
// expects), two triangles each, grown by `margin` at their edges: Embree's
// single-precision test must never miss a ray that meets the exact
// rectangle; the intersection filter then trims them back exactly.
Triangles rectangles(const SurfaceData& s, double margin) {
  Triangles m;
  const int first = s.kind == SurfaceKind::plane ? 4 : 0, last = s.kind == SurfaceKind::plane ? 4 : 5;
  for (int f = first; f <= last; ++f) {
    const int a = f / 2, b = (a + 1) % 3, c = (a + 2) % 3;
    const auto base = static_cast<unsigned>(m.vertices.size());
    constexpr int corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (const auto& corner : corners) {
      Eigen::Vector3d p;
      p[a] = (f % 2 == 0 ? 1 : -1) * s.half[a];
      p[b] = corner[0] * (s.half[b] + margin);
      p[c] = corner[1] * (s.half[c] + margin);
      m.vertices.push_back(p);
    }
    m.triangles.push_back({base, base + 1, base + 2});
    m.triangles.push_back({base, base + 2, base + 3});
  }
  return m;
}

Triangles heightfield(const Surface& d, const SurfaceData& s) {
  const double cells_per_m = d.frequency_per_m * d.cells_per_wavelength;
  const int nx = std::max(1, static_cast<int>(std::ceil(d.width_m * cells_per_m)));
  const int ny = std::max(1, static_cast<int>(std::ceil(d.height_m * cells_per_m)));
  Triangles m;
  m.vertices.reserve(static_cast<std::size_t>(nx + 1) * (ny + 1));
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = -s.half.x() + d.width_m * i / nx, y = -s.half.y() + d.height_m * j / ny;
      m.vertices.emplace_back(x, y, s.amplitude * std::sin(s.wavenumber * x) * std::sin(s.wavenumber * y));
    }
  m.triangles.reserve(2 * static_cast<std::size_t>(nx) * ny);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const auto v = static_cast<unsigned>(j * (nx + 1) + i), w = static_cast<unsigned>(nx + 1);
      m.triangles.push_back({v, v + 1, v + w + 1});
      m.triangles.push_back({v, v + w + 1, v + w});
    }
  return m;
}

// Trims the grown rectangles back to the exact ones, in double precision
// with the renderer's exact rays, so that a plane covers exactly the pixels
// the planar renderer covers.
void rectangleFilter(const RTCFilterFunctionNArguments* args) {
  const auto& s = *static_cast<const SurfaceData*>(args->geometryUserPtr);
  const auto* context = reinterpret_cast<const ExactRayContext*>(args->context);
  const Eigen::Vector3d o = s.surface_from_world * context->origin;
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] == 0) continue;
    const Eigen::Vector3d d = s.surface_from_world.linear() * context->directions[RTCRayN_id(args->ray, args->N, i)];
    ExactHit hit;
    if (!rectangleHit(s, RTCHitN_primID(args->hit, args->N, i), o, d, hit)) args->valid[i] = 0;
  }
}

void addTriangles(RaycastScene::Impl& impl, SurfaceData& s, const Triangles& m) {
  const embree::Geometry g = embree::newGeometry(impl.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = embree::newBuffer<std::array<float, 3>>(g, RTC_BUFFER_TYPE_VERTEX, RTC_FORMAT_FLOAT3, m.vertices.size());
  for (std::size_t i = 0; i < m.vertices.size(); ++i) {
    const Eigen::Vector3d w = s.world_from_surface * m.vertices[i];
    v[i] = {static_cast<float>(w.x()), static_cast<float>(w.y()), static_cast<float>(w.z())};
  }
  auto* t = embree::newBuffer<std::array<unsigned, 3>>(g, RTC_BUFFER_TYPE_INDEX, RTC_FORMAT_UINT3, m.triangles.size());
  std::copy(m.triangles.begin(), m.triangles.end(), t);
  if (s.kind == SurfaceKind::plane || s.kind == SurfaceKind::box) {
    rtcSetGeometryUserData(g.get(), &s);
    rtcSetGeometryIntersectFilterFunction(g.get(), rectangleFilter);
  }
  embree::commitGeometry(g);
  embree::attach(impl.scene, g);
  impl.triangles += m.triangles.size();
}

void addSphere(RaycastScene::Impl& impl, const SurfaceData& s) {
  const embree::Geometry g = embree::newGeometry(impl.device, RTC_GEOMETRY_TYPE_SPHERE_POINT);
  auto* v = embree::newBuffer<std::array<float, 4>>(g, RTC_BUFFER_TYPE_VERTEX, RTC_FORMAT_FLOAT4, 1);
  const Eigen::Vector3d c = s.world_from_surface.translation();
  *v = {static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z()), static_cast<float>(s.half.x())};
  embree::commitGeometry(g);
  embree::attach(impl.scene, g);
}

std::string label(std::size_t index, const Surface& d) {
  return "Surface " + std::to_string(index) + " (" + toString(d.kind) + (d.name.empty() ? "" : " '" + d.name + "'") +
         ")";
}

}  // namespace

RaycastScene::RaycastScene(const SceneDescription& description, int threads) : impl_(std::make_unique<Impl>()) {
  description.validate();
  if (threads < 0 || threads > 256) detail::fail("Scene build threads must be within 0..256, got ", threads, ".");
  Impl& impl = *impl_;
  impl.description = description;
  if (description.light) {
    impl.light = description.light;
    impl.light->towards_light.normalize();
  }
  impl.device = embree::newDevice();
  impl.scene = embree::newScene(impl.device);
  // Watertight intersection: without it a ray through a shared triangle
  // edge of a tessellated relief can slip between the two triangles and
  // leave a pixel with no depth.
  rtcSetSceneFlags(impl.scene.get(), RTC_SCENE_FLAG_ROBUST);

  // Geometry ids are attachment order, so surfaces[i] is geometry i. The
  // vector is sized first: the filters keep pointers into it.
  impl.surfaces.resize(description.surfaces.size());
  TextureCache textures;
  for (std::size_t i = 0; i < description.surfaces.size(); ++i) {
    const Surface& d = description.surfaces[i];
    SurfaceData& s = impl.surfaces[i];
    s.kind = d.kind;
    s.id = d.id;
    s.world_from_surface = d.world_from_surface;
    s.surface_from_world = d.world_from_surface.inverse();
    s.half = 0.5 * Eigen::Vector3d(d.width_m, d.height_m, d.depth_m);
    if (d.kind == SurfaceKind::sphere) s.half = Eigen::Vector3d(d.radius_m, d.radius_m, d.radius_m);
    s.amplitude = d.amplitude_m;
    s.wavenumber = 2 * std::numbers::pi * d.frequency_per_m;
    s.mapping = d.texture.mapping;
    s.material = d.material;
    try {
      s.texture = textures.get(d.texture);
      s.colour = textures.colour(d.texture);
    } catch (const InvalidArgument& e) {
      detail::fail(label(i, d), ": ", e.what());
    }
    s.texels_per_m = s.texture->cols / d.texture.scale_m;

    switch (d.kind) {
      case SurfaceKind::plane:
      case SurfaceKind::box: {
        // Far above Embree's single-precision error at this distance from
        // the origin, far below a texel.
        const double margin = 1e-5 * (1 + d.world_from_surface.translation().norm() + s.half.norm());
        addTriangles(impl, s, rectangles(s, margin));
        break;
      }
      case SurfaceKind::sphere:
        addSphere(impl, s);
        break;
      case SurfaceKind::heightfield: {
        Triangles m = heightfield(d, s);
        addTriangles(impl, s, m);
        s.vertices = std::move(m.vertices);
        s.triangles = std::move(m.triangles);
        break;
      }
      case SurfaceKind::mesh: {
        ObjMesh obj;
        try {
          obj = loadObj(d.mesh_path);
        } catch (const InvalidArgument& e) {
          detail::fail(label(i, d), ": ", e.what());
        }
        if (obj.corner_uv.empty() && d.texture.mapping == TextureMapping::uv)
          detail::fail(label(i, d), ": mesh file '", d.mesh_path,
                       "' has faces without texture coordinates (vt); use the planar or triplanar mapping.");
        Triangles m{std::move(obj.positions), std::move(obj.triangles)};
        for (Eigen::Vector3d& p : m.vertices) p *= d.mesh_scale;
        addTriangles(impl, s, m);
        s.vertices = std::move(m.vertices);
        s.triangles = std::move(m.triangles);
        s.corner_uv = std::move(obj.corner_uv);
        break;
      }
    }
  }
  // Embree builds with TBB; the arena bounds the threads it may use.
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] { embree::commitScene(impl.scene); });
}

RaycastScene::~RaycastScene() = default;
RaycastScene::RaycastScene(RaycastScene&&) noexcept = default;
RaycastScene& RaycastScene::operator=(RaycastScene&&) noexcept = default;

const SceneDescription& RaycastScene::description() const { return impl_->description; }
std::size_t RaycastScene::triangleCount() const { return impl_->triangles; }

}  // namespace histvs::sim
