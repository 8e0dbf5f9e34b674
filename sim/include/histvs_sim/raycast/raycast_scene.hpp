#pragma once
// The Embree scene of a SceneDescription, built and committed once; the
// renderer only reads it, so one RaycastScene serves any number of frames
// and threads.
#include <cstddef>
#include <memory>

#include "histvs_sim/raycast/scene_description.hpp"

namespace histvs::sim {

class RaycastScene {
 public:
  // Validates the description, reads its textures and meshes, tessellates
  // the heightfields and builds the acceleration structure on at most
  // `threads` threads (0: all cores). Throws InvalidArgument on bad input
  // (naming the surface) and EmbreeError when Embree fails.
  explicit RaycastScene(const SceneDescription& description, int threads = 0);
  ~RaycastScene();
  RaycastScene(RaycastScene&&) noexcept;
  RaycastScene& operator=(RaycastScene&&) noexcept;

  const SceneDescription& description() const;
  std::size_t triangleCount() const;

  // The renderer's view of the scene (raycast_scene_impl.hpp, private).
  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace histvs::sim
