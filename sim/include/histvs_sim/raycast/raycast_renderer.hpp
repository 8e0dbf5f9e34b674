#pragma once
// Primary-ray rendering of a RaycastScene: the image, the exact camera-frame
// depth and the object id of every pixel.
//
// Conventions are the planar renderer's (planar_renderer.hpp): the ray of
// pixel (u, v) has camera-frame direction ((u - u0) / px, (v - v0) / py, 1),
// cMo is the world frame in the camera frame, depth and object id belong to
// the ray through the pixel centre, and the image averages k x k samples,
// each taking the grey level `background` when it sees nothing. Depth is
// exact in double precision (exact_hit.hpp) before it is stored as float.
//
// Shading is the surface's albedo; under the scene's directional light (if
// any) it is Lambertian, albedo * (ambient + (1 - ambient) * max(0, n . l)),
// which depends on the surface point and never on the camera. Under a point
// light (the scene's, or the Illumination's in its place) it is Lambertian
// plus each surface's Blinn-Phong lobe with inverse-square falloff, and
// every surface casts shadows, found with Embree occlusion rays
// (shading.hpp, docs/lighting.md).
#include <array>
#include <memory>

#include <opencv2/core/mat.hpp>

#include "histvs/camera.hpp"
#include "histvs/pose.hpp"
#include "histvs_sim/raycast/raycast_scene.hpp"
#include "histvs_sim/render/scene_renderer.hpp"

namespace histvs::sim {

struct RaycastOptions {
  int supersampling = 1;  // k: k x k samples per pixel, averaged; 1..16
  int background = 0;     // grey level of samples that see nothing; 0..255
  int threads = 0;        // threads rendering tiles; 0: all cores
  // Render the textures' colour planes as well (TextureSpec::colour_path);
  // the image is then their luma.
  bool colour = false;
  void validate() const;
};

struct RaycastRendering {
  cv::Mat image;      // CV_8UC1
  cv::Mat depth;      // CV_32FC1, camera-frame Z in metres at the pixel centre; 0 where nothing is hit
  cv::Mat object_id;  // CV_32SC1, the hit surface's id at the pixel centre; -1 where nothing is hit
  long uncovered = 0;  // pixels whose centre ray hits nothing
  long rays = 0;       // rays cast: k^2 per pixel, plus the centre ray when k is even
  std::array<cv::Mat, 3> colour = {};  // CV_8UC1 R, G, B planes when colour is rendered, else empty
};

// Renders `scene` from a camera at pose cMo. Reuses the buffers of `out` when
// their size fits. The result does not depend on `options.threads`.
void renderRaycast(const RaycastScene& scene, const Pose& cMo, const CameraParameters& camera, int width, int height,
                   const RaycastOptions& options, RaycastRendering& out);
// The same lit by `illumination`: its point light replaces the scene's
// light, its material every surface's, and its disc casts a shadow.
void renderRaycast(const RaycastScene& scene, const Pose& cMo, const CameraParameters& camera, int width, int height,
                   const RaycastOptions& options, const Illumination& illumination, RaycastRendering& out);

// renderRaycast behind the SceneRenderer interface. The scene is shared:
// one RaycastScene serves every renderer that reads it, on any thread.
class RaycastRenderer : public SceneRenderer {
 public:
  explicit RaycastRenderer(std::shared_ptr<const RaycastScene> scene, RaycastOptions options = {});
  // The Rendering shares the buffers of last(), which the next call overwrites.
  void render(const Pose& cMo, const CameraParameters& camera, int width, int height, Rendering& out) override;
  std::string describe() const override;
  void setIllumination(const Illumination& illumination) override;
  const RaycastRendering& last() const { return last_; }

 private:
  std::shared_ptr<const RaycastScene> scene_;
  RaycastOptions options_;
  Illumination illumination_;
  RaycastRendering last_;
};

}  // namespace histvs::sim
