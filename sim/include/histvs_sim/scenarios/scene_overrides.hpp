#pragma once
// What `histvs servo` takes to build a scene, for the studies (study compare
// and study depth, docs/usage.md): a texture image for the plane, a YAML
// scene for the ray caster in place of the plane, the desired distance, the
// plane's size, the camera and the image size. Fields left empty or zero keep
// what the study's scenario or scenes have, so a study on the presets is what
// it always was.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "histvs/camera.hpp"
#include "histvs_sim/scenarios/scenario.hpp"

namespace histvs::sim {

struct SceneOverrides {
  std::string texture;  // an image file
  std::string scene;    // a YAML scene (docs/scene-format.md)
  double distance_m = 0;
  double plane_width_m = 0, plane_height_m = 0;
  std::optional<CameraParameters> camera;
  int width = 0, height = 0;

  bool empty() const;
  // Throws InvalidArgument naming the first bad field: a file that does not
  // exist or does not load (the texture decoded, the scene parsed), a size
  // or distance that is not positive, a texture or plane size with a scene.
  void validate() const;
  // The same with the files' paths absolute, as study.json records them, so
  // that a shard started from another folder and a merge see the same study.
  SceneOverrides resolved() const;
  // Applies the overrides to a scenario's scene as histvs servo's options
  // do (--distance moves the constant depth with it; a scene file is built
  // once here and shared by every copy of `s`). Throws InvalidArgument when
  // a texture or plane size meets a ray-cast scene.
  void applyTo(Scene& s) const;
};

// The set fields into a study's definition (nothing when empty, so that
// study.json files written before these options describe the same study),
// and back (absent keys: not set).
void addTo(nlohmann::json& j, const SceneOverrides& o);
SceneOverrides sceneOverridesFromJson(const nlohmann::json& j);

}  // namespace histvs::sim
