#include "histvs_sim/raycast/scene_description.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "histvs/error.hpp"

namespace histvs::sim {

const char* toString(SurfaceKind kind) {
  switch (kind) {
    case SurfaceKind::plane: return "plane";
    case SurfaceKind::box: return "box";
    case SurfaceKind::sphere: return "sphere";
    case SurfaceKind::heightfield: return "heightfield";
    case SurfaceKind::mesh: return "mesh";
  }
  return "?";
}

const char* toString(TextureKind kind) { return kind == TextureKind::image ? "image" : "procedural"; }

const char* toString(TextureMapping mapping) {
  switch (mapping) {
    case TextureMapping::uv: return "uv";
    case TextureMapping::planar: return "planar";
    case TextureMapping::triplanar: return "triplanar";
  }
  return "?";
}

namespace {

bool positive(double x) { return std::isfinite(x) && x > 0; }

void requirePositive(const std::string& who, const char* field, double value) {
  if (!positive(value)) detail::fail(who, ": ", field, " must be finite and positive, got ", value, ".");
}

}  // namespace

void TextureSpec::validate() const {
  if (kind == TextureKind::image && path.empty()) detail::fail("An image texture needs a file path.");
  if (kind == TextureKind::procedural && (width < 2 || height < 2 || width > 8192 || height > 8192))
    detail::fail("A procedural texture's size must be within 2..8192 pixels, got ", width, " x ", height, ".");
  if (!positive(scale_m) || scale_m < 1e-6 || scale_m > 1e6)
    detail::fail("The texture's scale_m must be between 1e-6 and 1e6 metres, got ", scale_m, ".");
}

void Surface::validate() const {
  const std::string who = std::string("The ") + toString(kind) + (name.empty() ? "" : " '" + name + "'");
  if (id < 0) detail::fail(who, ": id must be >= 0, got ", id, ".");
  if (!world_from_surface.matrix().allFinite()) detail::fail(who, ": the pose is not finite.");
  switch (kind) {
    case SurfaceKind::box:
      requirePositive(who, "depth_m", depth_m);
      [[fallthrough]];
    case SurfaceKind::plane:
      requirePositive(who, "width_m", width_m);
      requirePositive(who, "height_m", height_m);
      break;
    case SurfaceKind::sphere:
      requirePositive(who, "radius_m", radius_m);
      break;
    case SurfaceKind::heightfield: {
      requirePositive(who, "width_m", width_m);
      requirePositive(who, "height_m", height_m);
      if (!std::isfinite(amplitude_m)) detail::fail(who, ": amplitude_m must be finite, got ", amplitude_m, ".");
      if (!(std::isfinite(frequency_per_m) && frequency_per_m >= 0))
        detail::fail(who, ": frequency_per_m must be finite and >= 0, got ", frequency_per_m, ".");
      if (cells_per_wavelength < 2 || cells_per_wavelength > 1024)
        detail::fail(who, ": cells_per_wavelength must be within 2..1024, got ", cells_per_wavelength, ".");
      // The tessellation must stay a reasonable mesh: 4096 cells a side is
      // 33 M triangles.
      const double cells = std::max(width_m, height_m) * frequency_per_m * cells_per_wavelength;
      if (cells > 4096)
        detail::fail(who, ": ", frequency_per_m, " cycles/m over ", std::max(width_m, height_m), " m at ",
                     cells_per_wavelength, " cells per wavelength needs ", std::ceil(cells),
                     " cells a side; the limit is 4096.");
      break;
    }
    case SurfaceKind::mesh:
      if (mesh_path.empty()) detail::fail(who, ": a mesh needs an OBJ file path.");
      requirePositive(who, "mesh_scale", mesh_scale);
      break;
  }
  try {
    texture.validate();
    material.validate();
  } catch (const InvalidArgument& e) {
    detail::fail(who, ": ", e.what());
  }
}

void DirectionalLight::validate() const {
  if (!towards_light.allFinite() || towards_light.norm() == 0)
    detail::fail("The light direction must be finite and non-zero, got (", towards_light.transpose(), ").");
  if (!(ambient >= 0 && ambient <= 1)) detail::fail("The light's ambient part must be within 0..1, got ", ambient, ".");
}

void SceneDescription::validate() const {
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    try {
      surfaces[i].validate();
    } catch (const InvalidArgument& e) {
      detail::fail("Surface ", i, ": ", e.what());
    }
  }
  if (light) light->validate();
  if (point_light) point_light->validate();
  if (light && point_light) detail::fail("A scene has one light: a directional or a point light, got both.");
}

}  // namespace histvs::sim
