#include "histvs_sim/raycast/scene_presets.hpp"

#include <Eigen/Geometry>

#include "histvs_sim/render/texture.hpp"

namespace histvs::sim {

TextureSpec defaultTextureSpec() {
  TextureSpec t;
  const std::string klimt = defaultTexturePath();
  if (!klimt.empty()) {
    t.kind = TextureKind::image;
    t.path = klimt;
    t.colour_path = defaultColourTexturePath();
  }
  return t;
}

SceneDescription planeWithObject(const PlaneWithObjectOptions& o) {
  SceneDescription d;
  Surface plane;
  plane.kind = SurfaceKind::plane;
  plane.name = "plane";
  plane.id = 0;
  plane.width_m = o.plane_width_m;
  plane.height_m = o.plane_height_m;
  plane.texture = o.plane_texture;
  d.surfaces.push_back(plane);

  Surface object;
  object.id = 1;
  object.texture = o.object_texture;
  const double half = 0.5 * o.object_size_m;
  if (o.shape == ObjectShape::box) {
    object.kind = SurfaceKind::box;
    object.name = "box";
    object.width_m = object.height_m = object.depth_m = o.object_size_m;
  } else {
    object.kind = SurfaceKind::sphere;
    object.name = "sphere";
    object.radius_m = half;
  }
  // Resting on the plane, on the camera's side.
  object.world_from_surface = Pose::Identity();
  object.world_from_surface.translation() = Eigen::Vector3d(o.object_position_m.x(), o.object_position_m.y(), -half);
  d.surfaces.push_back(object);
  d.validate();
  return d;
}

SceneDescription table() {
  SceneDescription d;
  const auto add = [&d](SurfaceKind kind, const char* name, int id, const Eigen::Vector3d& at, TextureSpec texture) {
    Surface s;
    s.kind = kind;
    s.name = name;
    s.id = id;
    s.world_from_surface.translation() = at;
    s.texture = std::move(texture);
    d.surfaces.push_back(s);
    return &d.surfaces.back();
  };
  Surface* top = add(SurfaceKind::plane, "top", 0, {0, 0, 0}, defaultTextureSpec());
  top->width_m = 2.0;
  top->height_m = 1.5;
  const TextureSpec solid{TextureKind::procedural, {}, 2, 640, 480, TextureMapping::triplanar, 0.25};
  Surface* box = add(SurfaceKind::box, "box", 1, {0.12, -0.08, -0.04}, solid);
  box->width_m = box->height_m = box->depth_m = 0.08;
  box->world_from_surface.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  TextureSpec ball_texture = solid;
  ball_texture.seed = 3;
  add(SurfaceKind::sphere, "ball", 2, {-0.14, 0.1, -0.04}, ball_texture)->radius_m = 0.04;
  TextureSpec floor_texture{TextureKind::procedural, {}, 5, 1280, 960, TextureMapping::uv, 1.0};
  Surface* floor = add(SurfaceKind::plane, "floor", 3, {0, 0, 0.4}, floor_texture);
  floor->width_m = 6.0;
  floor->height_m = 4.5;
  d.validate();
  return d;
}

SceneDescription relief(double amplitude_m, double frequency_per_m, const ReliefOptions& o) {
  SceneDescription d;
  Surface s;
  s.kind = SurfaceKind::heightfield;
  s.name = "relief";
  s.width_m = o.width_m;
  s.height_m = o.height_m;
  s.amplitude_m = amplitude_m;
  s.frequency_per_m = frequency_per_m;
  s.cells_per_wavelength = o.cells_per_wavelength;
  s.texture = o.texture;
  d.surfaces.push_back(s);
  d.validate();
  return d;
}

}  // namespace histvs::sim
