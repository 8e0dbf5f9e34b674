#pragma once
// Exact per-pixel ray-plane intersection with bilinear texture sampling and
// optional k x k supersampling. Every pixel is drawn, the last row and
// column included.
//
// Pixels that see no texture (the ray misses the rectangle, meets the plane
// behind the camera, or runs parallel to it, as when the plane is seen
// edge-on) take the grey level `background` and depth 0, and are counted in
// `uncovered`: an honest picture of an empty view, never a crash.
#include <opencv2/core/mat.hpp>

#include "histvs/camera.hpp"
#include "histvs/pose.hpp"
#include "histvs_sim/planar_scene.hpp"
#include "histvs_sim/scene_renderer.hpp"

namespace histvs::sim {

struct RenderOptions {
  int supersampling = 1;  // k: k x k samples per pixel, averaged
  int background = 0;     // grey level of pixels that see no texture
  int threads = 1;        // 1..256; the image does not depend on it
  void validate() const;
};

// Renders `scene` seen from a camera at pose cMo (the object in the camera
// frame). Reuses the buffers of `out` when their size fits.
void renderPlanar(const PlanarScene& scene, const Pose& cMo, const CameraParameters& camera, int width, int height,
                  const RenderOptions& options, Rendering& out);

// renderPlanar behind the SceneRenderer interface.
class PlanarRenderer : public SceneRenderer {
 public:
  // Validates the scene and the options.
  explicit PlanarRenderer(PlanarScene scene, RenderOptions options = {});
  void render(const Pose& cMo, const CameraParameters& camera, int width, int height, Rendering& out) override;
  std::string describe() const override;
  const PlanarScene& scene() const { return scene_; }

 private:
  PlanarScene scene_;
  RenderOptions options_;
};

}  // namespace histvs::sim
