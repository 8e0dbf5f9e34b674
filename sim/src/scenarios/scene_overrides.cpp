#include "histvs_sim/scenarios/scene_overrides.hpp"

#include <cmath>
#include <filesystem>
#include <memory>

#include "histvs/error.hpp"
#include "histvs_sim/raycast/scene_loader.hpp"
#include "histvs_sim/render/texture.hpp"

namespace histvs::sim {

bool SceneOverrides::empty() const {
  return texture.empty() && scene.empty() && distance_m == 0 && plane_width_m == 0 && plane_height_m == 0 && !camera &&
         width == 0 && height == 0;
}

void SceneOverrides::validate() const {
  if (!texture.empty() && !scene.empty())
    detail::fail("--texture shapes the planar scene; a ray-cast scene (--scene ", scene,
                 ") names its own surfaces and textures.");
  if ((plane_width_m != 0 || plane_height_m != 0) && !scene.empty())
    detail::fail("--plane-size shapes the planar scene; a ray-cast scene (--scene ", scene, ") has its own sizes.");
  if (!texture.empty()) (void)loadTexture(texture);
  if (!scene.empty()) (void)loadSceneFile(scene);
  if (!(std::isfinite(distance_m) && distance_m >= 0))
    detail::fail("--distance must be a positive distance in metres, got ", distance_m, ".");
  if (!(std::isfinite(plane_width_m) && plane_width_m >= 0 && std::isfinite(plane_height_m) && plane_height_m >= 0) ||
      ((plane_width_m == 0) != (plane_height_m == 0)))
    detail::fail("--plane-size must be two positive sizes in metres, got ", plane_width_m, " x ", plane_height_m, ".");
  if (camera) camera->validate();
  if (width < 0 || height < 0 || (width == 0) != (height == 0))
    detail::fail("--image-size must be two positive integers, got ", width, " x ", height, ".");
}

SceneOverrides SceneOverrides::resolved() const {
  SceneOverrides r = *this;
  namespace fs = std::filesystem;
  if (!r.texture.empty()) r.texture = fs::absolute(r.texture).lexically_normal().string();
  if (!r.scene.empty()) r.scene = fs::absolute(r.scene).lexically_normal().string();
  return r;
}

void SceneOverrides::applyTo(Scene& s) const {
  if (!scene.empty()) {
    s.raycast_scene = std::make_shared<const RaycastScene>(loadSceneFile(scene));
    s.scene_name = scene;
  }
  if (s.raycast_scene && (!texture.empty() || plane_width_m > 0))
    detail::fail(!texture.empty() ? "--texture" : "--plane-size", " shapes the planar scene; the study's scene (",
                 s.scene_name, ") is ray-cast and names its own surfaces.");
  if (!texture.empty()) s.texture_path = texture;
  if (plane_width_m > 0) {
    s.plane_width_m = plane_width_m;
    s.plane_height_m = plane_height_m;
  }
  if (distance_m > 0) {
    if (s.constant_z == s.distance_m) s.constant_z = distance_m;
    s.distance_m = distance_m;
  }
  if (camera) s.camera = *camera;
  if (width > 0) {
    s.width = width;
    s.height = height;
  }
}

void addTo(nlohmann::json& j, const SceneOverrides& o) {
  if (!o.texture.empty()) j["texture"] = o.texture;
  if (!o.scene.empty()) j["scene"] = o.scene;
  if (o.distance_m > 0) j["distance_m"] = o.distance_m;
  if (o.plane_width_m > 0) j["plane_size_m"] = {o.plane_width_m, o.plane_height_m};
  if (o.camera) j["camera"] = {o.camera->px, o.camera->py, o.camera->u0, o.camera->v0};
  if (o.width > 0) j["image_size"] = {o.width, o.height};
}

SceneOverrides sceneOverridesFromJson(const nlohmann::json& j) {
  SceneOverrides o;
  o.texture = j.value("texture", "");
  o.scene = j.value("scene", "");
  o.distance_m = j.value("distance_m", 0.0);
  if (j.contains("plane_size_m")) {
    const auto p = j.at("plane_size_m").get<std::vector<double>>();
    if (p.size() != 2) detail::fail("plane_size_m must be two sizes, got ", p.size(), ".");
    o.plane_width_m = p[0];
    o.plane_height_m = p[1];
  }
  if (j.contains("camera")) {
    const auto c = j.at("camera").get<std::vector<double>>();
    if (c.size() != 4) detail::fail("camera must be px, py, u0, v0, got ", c.size(), " numbers.");
    o.camera = CameraParameters{c[0], c[1], c[2], c[3]};
  }
  if (j.contains("image_size")) {
    const auto s = j.at("image_size").get<std::vector<int>>();
    if (s.size() != 2) detail::fail("image_size must be width and height, got ", s.size(), " numbers.");
    o.width = s[0];
    o.height = s[1];
  }
  return o;
}

}  // namespace histvs::sim
