#pragma once
// Test views of the simulator's suites, drawn by the simulator's planar
// renderer (the library's suites draw theirs with lib/planar_view.hpp,
// whose Texture choice they share): the paper's planar scenes with the
// Klimt photograph (when installed) or the procedural texture.
#include <string>

#include "histvs/opencv_interop.hpp"
#include "histvs_sim/render/planar_renderer.hpp"
#include "histvs_sim/render/texture.hpp"
#include "histvs_sim/scenarios/scenario.hpp"
#include "lib/planar_view.hpp"

namespace histvs::test {

inline cv::Mat simTexture(Texture t) {
  if (t == Texture::klimt && !sim::defaultTexturePath().empty()) return sim::loadTexture(sim::defaultTexturePath());
  return sim::proceduralTexture(640, 480, 7);
}

struct SimView {
  sim::PlanarScene scene;
  CameraParameters camera;
  int width = 320, height = 240;
  double distance = 0.8;
  sim::RenderOptions render;

  // Pose of the object for a camera displaced by cdMc from the desired one.
  Pose cMo(const Pose& cdMc = Pose::Identity()) const {
    Vector6d d;
    d << 0, 0, distance, 0, 0, 0;
    return cdMc.inverse() * poseFromVector(d);
  }
  cv::Mat image(const Pose& cdMc = Pose::Identity()) const {
    sim::Rendering r;
    sim::renderPlanar(scene, cMo(cdMc), camera, width, height, render, r);
    return r.image;
  }
};

// The paper-6dof scene (plane 1.44 x 1.032 m at 0.8 m, 45 deg field of view).
inline SimView simPaperView(Texture t) {
  SimView v;
  v.scene.texture = simTexture(t);
  v.scene.width_m = 1.44;
  v.scene.height_m = 1.032;
  v.camera = {386, 386, 160, 120};
  v.distance = 0.8;
  return v;
}

}  // namespace histvs::test
