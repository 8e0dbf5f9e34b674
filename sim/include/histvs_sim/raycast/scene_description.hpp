#pragma once
// A scene for the ray-cast renderer as plain data: surfaces with a kind, a
// pose in the world frame, sizes and a texture, and an optional light. It is
// built by hand, by the presets (scene_presets.hpp), or from a YAML file
// (scene_loader.hpp, format in docs/scene-format.md); RaycastScene turns it
// into an Embree scene.
//
// Every surface lives in its own frame, placed in the world by
// `world_from_surface`. The conventions follow PlanarScene, so that a plane
// surface with the identity pose is exactly the planar renderer's scene.
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "histvs/pose.hpp"
#include "histvs_sim/render/shading.hpp"

namespace histvs::sim {

enum class SurfaceKind {
  plane,        // z = 0, centred, width_m along x, height_m along y
  box,          // centred, width_m x height_m x depth_m along x, y, z
  sphere,       // centred, radius_m
  heightfield,  // z = amplitude sin(2 pi f x) sin(2 pi f y) over the plane's rectangle
  mesh,         // triangles of an OBJ file, coordinates times mesh_scale
};

enum class TextureKind {
  image,       // an image file, read as 8-bit grey
  procedural,  // proceduralTexture(width, height, seed) from texture.hpp
};

enum class TextureMapping {
  uv,         // the surface's own parametrisation, the whole image once, clamped at its edges
  planar,     // projected along the surface's z axis, repeated
  triplanar,  // projected along x, y and z, blended by the normal, repeated
};

struct TextureSpec {
  TextureKind kind = TextureKind::procedural;
  std::string path;  // image: the file
  unsigned seed = 1;  // procedural
  int width = 640;    // procedural, pixels
  int height = 480;
  TextureMapping mapping = TextureMapping::uv;
  // planar and triplanar: metres covered by the image's width (texels are
  // square); the image repeats beyond that.
  double scale_m = 1.0;
  // image: the file colour rendering reads (RaycastOptions::colour), of the
  // size of `path`'s image; empty: `path` itself. The default texture
  // pairs the grey Klimt with the colour one.
  std::string colour_path = {};

  void validate() const;
};

struct Surface {
  SurfaceKind kind = SurfaceKind::plane;
  std::string name;  // for messages only
  int id = 0;        // written to the object-id mask; >= 0
  Pose world_from_surface = Pose::Identity();
  double width_m = 0;   // plane, box, heightfield
  double height_m = 0;  // plane, box, heightfield
  double depth_m = 0;   // box
  double radius_m = 0;  // sphere
  double amplitude_m = 0;       // heightfield; the sign flips the relief
  double frequency_per_m = 0;   // heightfield, cycles per metre
  int cells_per_wavelength = 32;  // heightfield tessellation
  std::string mesh_path;  // mesh: the OBJ file
  double mesh_scale = 1;  // mesh: metres per OBJ unit
  TextureSpec texture;
  // Under a point light: the specular lobe (ks 0: Lambertian only).
  Material material;

  // Throws InvalidArgument naming the surface and the offending field.
  void validate() const;
};

// A directional light fixed in the world. Lambertian shading under it keeps
// every surface point's brightness independent of the camera, which is the
// servo's brightness-constancy assumption.
struct DirectionalLight {
  Eigen::Vector3d towards_light{0, 0, -1};  // world frame, need not be unit
  double ambient = 0.3;                     // 0..1: the part not shaded by the normal

  void validate() const;
};

struct SceneDescription {
  std::vector<Surface> surfaces;
  std::optional<DirectionalLight> light;  // absent: albedo only
  // A point light (shading.hpp) in place of the directional one, shading
  // with Blinn-Phong and casting shadows; at most one of the two.
  std::optional<PointLight> point_light;

  void validate() const;
};

const char* toString(SurfaceKind kind);
const char* toString(TextureKind kind);
const char* toString(TextureMapping mapping);

}  // namespace histvs::sim
