#include "histvs_sim/raycast/occlusion_scenes.hpp"

#include <cmath>
#include <numbers>
#include <sstream>

#include "histvs/error.hpp"
#include "histvs_sim/raycast/scene_presets.hpp"

namespace histvs::sim {

const char* toString(Backdrop b) {
  switch (b) {
    case Backdrop::wall:
      return "wall";
    case Backdrop::slanted:
      return "slanted";
    case Backdrop::nothing:
      return "nothing";
  }
  return "?";
}

Backdrop parseBackdrop(const std::string& text) {
  for (Backdrop b : {Backdrop::wall, Backdrop::slanted, Backdrop::nothing})
    if (text == toString(b)) return b;
  detail::fail("Unknown backdrop '", text, "'; expected wall, slanted or nothing.");
}

std::string OcclusionSceneSpec::name() const {
  std::ostringstream s;
  s << toString(backdrop);
  if (backdrop != Backdrop::nothing) s << "-" << depth_ratio;
  s << (textured_objects ? "-textured" : "-flat");
  return s.str();
}

SceneDescription occlusionScene(const OcclusionSceneSpec& spec, double z) {
  if (!(std::isfinite(z) && z > 0)) detail::fail("The object distance must be finite and positive, got ", z, ".");
  if (spec.backdrop != Backdrop::nothing && !(std::isfinite(spec.depth_ratio) && spec.depth_ratio >= 1.3))
    detail::fail("The wall's depth ratio must be at least 1.3 (the objects are 0.25 Z deep), got ", spec.depth_ratio,
                 ".");
  SceneDescription d;
  d.light = DirectionalLight{{0.3, -0.5, -1.0}, 0.3};
  // Flat-shaded: a procedural texture stretched over 100 km is one albedo
  // across the object; only the light's shading of its faces shows.
  const TextureSpec flat{TextureKind::procedural, {}, 5, 640, 480, TextureMapping::triplanar, 1e5};
  auto objectTexture = [&](unsigned seed) {
    // 2 z across the texture: about a texel per pixel, no aliasing.
    return spec.textured_objects
               ? TextureSpec{TextureKind::procedural, {}, seed, 640, 480, TextureMapping::triplanar, 2 * z}
               : flat;
  };
  // Sizes scale with z, so the image is the same at any distance: the box
  // covers about a quarter of a 45 deg view, the sphere an eighth, apart.
  Surface box;
  box.kind = SurfaceKind::box;
  box.name = "box";
  box.id = 1;
  box.width_m = 0.4 * z;
  box.height_m = 0.32 * z;
  box.depth_m = 0.25 * z;
  box.world_from_surface.translation() = Eigen::Vector3d(-0.16 * z, -0.06 * z, 0.5 * box.depth_m);
  box.texture = objectTexture(2);
  d.surfaces.push_back(box);
  Surface ball;
  ball.kind = SurfaceKind::sphere;
  ball.name = "sphere";
  ball.id = 2;
  ball.radius_m = 0.15 * z;
  ball.world_from_surface.translation() = Eigen::Vector3d(0.22 * z, 0.12 * z, 0.0);
  ball.texture = objectTexture(3);
  d.surfaces.push_back(ball);
  if (spec.backdrop == Backdrop::nothing) {
    d.validate();
    return d;
  }
  // Wide enough to fill the view from 5 cm and 10 deg off at any ratio.
  const double zw = spec.depth_ratio * z;
  const double slant = spec.backdrop == Backdrop::slanted ? 40.0 * std::numbers::pi / 180 : 0.0;
  Surface wall;
  wall.kind = SurfaceKind::plane;
  wall.name = "wall";
  wall.id = 0;
  wall.width_m = (1.3 * zw + 0.2) / std::cos(slant);
  wall.height_m = 0.85 * (1.3 * zw + 0.2);
  wall.texture = defaultTextureSpec();
  Vector6d pose;
  pose << 0, 0, zw - z, 0, slant, 0;
  wall.world_from_surface = poseFromVector(pose);
  d.surfaces.push_back(wall);
  d.validate();
  return d;
}

std::vector<OcclusionSceneSpec> occlusionFamilies(const std::vector<Backdrop>& backdrops,
                                                  const std::vector<double>& ratios) {
  std::vector<OcclusionSceneSpec> out;
  for (Backdrop b : backdrops)
    for (bool textured : {true, false}) {
      if (b == Backdrop::nothing) {
        out.push_back({b, 0, textured});
        continue;
      }
      // One slanted wall, at the middle of the ratios: the angle is what it adds.
      if (b == Backdrop::slanted) {
        out.push_back({b, 3, textured});
        continue;
      }
      for (double r : ratios) out.push_back({b, r, textured});
    }
  return out;
}

}  // namespace histvs::sim
