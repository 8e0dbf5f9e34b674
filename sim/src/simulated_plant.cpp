#include "histvs_sim/simulated_plant.hpp"

#include <limits>

#include "histvs/error.hpp"
#include "histvs/opencv_interop.hpp"
#include "histvs_sim/texture.hpp"

namespace histvs::sim {

void markNothingSeen(Rendering& r) {
  if (r.uncovered > 0) r.depth.setTo(std::numeric_limits<float>::infinity(), r.depth <= 0);
}

SimulatedPlant::SimulatedPlant(std::unique_ptr<SceneRenderer> renderer, const CameraParameters& camera, int width,
                               int height, const Pose& cdMo, const Pose& cdMc, double constant_z)
    : renderer_(std::move(renderer)),
      camera_(camera),
      width_(width),
      height_(height),
      cdMo_(cdMo),
      wMc_((cdMc.inverse() * cdMo).inverse()),
      constant_z_(constant_z) {
  if (!renderer_) detail::fail("The simulated plant needs a renderer, got none.");
  camera_.validate();
  if (!(std::isfinite(constant_z) && constant_z > 0))
    detail::fail("Constant depth Z must be finite and positive, got ", constant_z, ".");
}

const Rendering& SimulatedPlant::renderAt(const Pose& cMo) {
  renderer_->render(cMo, camera_, width_, height_, rendering_);
  markNothingSeen(rendering_);
  return rendering_;
}

Frame SimulatedPlant::observe() {
  renderAt(cMo());
  const bool colour = !rendering_.colour[0].empty();
  if (perturbations_.any()) {
    if (colour) {
      // The light falls on every channel; the grey image stays their luma.
      for (std::size_t c = 0; c < 3; ++c)
        applyPerturbations(perturbations_, frames_, rendering_.colour[c], occluder_face_, static_cast<int>(c) + 1);
      lumaOf(rendering_.colour, rendering_.image);
    } else {
      applyPerturbations(perturbations_, frames_, rendering_.image, occluder_face_);
    }
  }
  ++frames_;
  Frame f;
  f.image = greyView(rendering_.image);
  f.depth_map = depthView(rendering_.depth);
  f.constant_z = constant_z_;
  if (colour)
    for (std::size_t c = 0; c < 3; ++c) f.colour[c] = greyView(rendering_.colour[c]);
  return f;
}

void SimulatedPlant::setPerturbations(const Perturbations& p) {
  p.validate();
  perturbations_ = p;
}

void SimulatedPlant::setRobot(const RobotOptions& r) { robot_ = SimulatedRobot(r); }

void SimulatedPlant::actuate(const Vector6d& v, double dt) {
  if (!v.allFinite()) detail::fail("The velocity is not finite.");
  const Pose motion = robot_.advance(v, dt);
  travel_m_ += motion.translation().norm();
  wMc_ = wMc_ * motion;
}

std::optional<PoseError> SimulatedPlant::poseError() const { return histvs::poseError(cdMc()); }

}  // namespace histvs::sim
