#pragma once
// What the simulator draws through: the planar renderer (planar_renderer.hpp)
// or the Embree ray caster (raycast/raycast_renderer.hpp). The plant, the
// fidelity measure and the studies see only this interface, so every one of
// them runs on planar and non-planar scenes alike.
#include <array>
#include <string>

#include <opencv2/core/mat.hpp>

#include "histvs/camera.hpp"
#include "histvs/pose.hpp"
#include "histvs_sim/render/shading.hpp"

namespace histvs::sim {

struct Rendering {
  // CV_8UC1; for a colour scene, the luma of `colour` (lumaOf in texture.hpp).
  cv::Mat image;
  cv::Mat depth;  // CV_32FC1, camera-frame Z in metres at the pixel centre; 0 where nothing is seen
  long uncovered = 0;  // pixels that see no surface
  // CV_8UC1 each: the R, G and B planes of a colour scene; empty for a grey one.
  std::array<cv::Mat, 3> colour = {};
};

class SceneRenderer {
 public:
  virtual ~SceneRenderer() = default;
  // The image and exact depth seen by a camera at pose cMo (the scene's
  // frame in the camera frame). May reuse the buffers of `out`; the result
  // depends on the arguments and the illumination set, never on earlier
  // renders.
  virtual void render(const Pose& cMo, const CameraParameters& camera, int width, int height, Rendering& out) = 0;
  // One line for reports: the renderer and its scene.
  virtual std::string describe() const = 0;
  // The light the following renders add to the scene's (shading.hpp): a
  // point light, a material and a shadow disc, drawn whenever given (the
  // plant gives the disc from its start iteration on). Throws
  // InvalidArgument on a bad one.
  virtual void setIllumination(const Illumination& illumination) = 0;
};

}  // namespace histvs::sim
