#pragma once
// Exact per-pixel ray-plane intersection with bilinear texture sampling and
// optional k x k supersampling. Every pixel is drawn, the last row and
// column included.
//
// Pixels that see no texture (the ray misses the rectangle, meets the plane
// behind the camera, or runs parallel to it, as when the plane is seen
// edge-on) take the grey level `background` and depth 0, and are counted in
// `uncovered`: an honest picture of an empty view, never a crash.
//
// Under a point light (shading.hpp) each sample is shaded analytically from
// its 3D point on the plane and the plane's normal (docs/lighting.md
// [planar-shading]); without one the albedo is drawn as it always was.
#include <opencv2/core/mat.hpp>

#include "histvs/camera.hpp"
#include "histvs/pose.hpp"
#include "histvs_sim/render/planar_scene.hpp"
#include "histvs_sim/render/scene_renderer.hpp"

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
// The same lit by `illumination` (its material is the plane's; the disc,
// if any, casts its shadow). An empty one gives renderPlanar's image above.
void renderPlanar(const PlanarScene& scene, const Pose& cMo, const CameraParameters& camera, int width, int height,
                  const RenderOptions& options, const Illumination& illumination, Rendering& out);

// renderPlanar behind the SceneRenderer interface.
class PlanarRenderer : public SceneRenderer {
 public:
  // Validates the scene and the options.
  explicit PlanarRenderer(PlanarScene scene, RenderOptions options = {});
  void render(const Pose& cMo, const CameraParameters& camera, int width, int height, Rendering& out) override;
  std::string describe() const override;
  void setIllumination(const Illumination& illumination) override;
  const PlanarScene& scene() const { return scene_; }

 private:
  PlanarScene scene_;
  RenderOptions options_;
  Illumination illumination_;
};

}  // namespace histvs::sim
