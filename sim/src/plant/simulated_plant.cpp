#include "histvs_sim/plant/simulated_plant.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>

#include <opencv2/core.hpp>

#include "histvs/error.hpp"
#include "histvs/opencv_interop.hpp"
#include "histvs_sim/render/texture.hpp"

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
      start_(wMc_.translation()),
      constant_z_(constant_z) {
  if (!renderer_) detail::fail("The simulated plant needs a renderer, got none.");
  camera_.validate();
  if (!(std::isfinite(constant_z) && constant_z > 0))
    detail::fail("Constant depth Z must be finite and positive, got ", constant_z, ".");
}

void SimulatedPlant::illuminate() {
  Illumination il = perturbations_.illumination;
  if (!il.any()) return;
  if (il.light && il.light->reference_distance_m == 0) il.light->reference_distance_m = cdMo_.translation().norm();
  if (il.shadow && frames_ < il.shadow->start_iteration) il.shadow.reset();
  renderer_->setIllumination(il);
}

const Rendering& SimulatedPlant::renderAt(const Pose& cMo) {
  illuminate();
  renderer_->render(cMo, camera_, width_, height_, rendering_);
  markNothingSeen(rendering_);
  return rendering_;
}

void SimulatedPlant::blurredImage(const MotionBlur& blur, Rendering& out) {
  blur.validate();
  illuminate();
  const int k = blur.subframes;
  std::array<cv::Mat, 4> sums;  // grey, or R, G, B
  bool colour = false;
  for (int j = 0; j < k; ++j) {
    const double tau = blur.exposure_s * (1 - (j + 0.5) / k);
    const Vector6d back = last_dt_ > 0 ? Vector6d(-last_motion_ * (tau / last_dt_)) : Vector6d::Zero();
    renderer_->render((wMc_ * expSE3(back)).inverse(), camera_, width_, height_, subframe_);
    colour = !subframe_.colour[0].empty();
    for (std::size_t c = 0; c < (colour ? 3u : 1u); ++c) {
      const cv::Mat& plane = colour ? subframe_.colour[c] : subframe_.image;
      if (j == 0) sums[c] = cv::Mat::zeros(height_, width_, CV_32SC1);
      cv::add(sums[c], plane, sums[c], cv::noArray(), CV_32S);
    }
  }
  // The rounded mean: (sum + k / 2) / k in integers.
  auto mean = [&](const cv::Mat& sum, cv::Mat& plane) {
    plane.create(height_, width_, CV_8UC1);
    for (int v = 0; v < height_; ++v) {
      const std::int32_t* s = sum.ptr<std::int32_t>(v);
      std::uint8_t* p = plane.ptr<std::uint8_t>(v);
      for (int u = 0; u < width_; ++u) p[u] = static_cast<std::uint8_t>((s[u] + k / 2) / k);
    }
  };
  if (colour) {
    for (std::size_t c = 0; c < 3; ++c) mean(sums[c], out.colour[c]);
    lumaOf(out.colour, out.image);
  } else {
    for (cv::Mat& c : out.colour) c.release();
    mean(sums[0], out.image);
  }
}

Frame SimulatedPlant::observe() {
  renderAt(cMo());
  if (perturbations_.blur.active()) {
    blurredImage(perturbations_.blur, blurred_);
    blurred_.image.copyTo(rendering_.image);
    for (std::size_t c = 0; c < 3; ++c)
      if (!blurred_.colour[c].empty()) blurred_.colour[c].copyTo(rendering_.colour[c]);
  }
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
  if (perturbations_.blur.active()) {
    last_motion_ = logSE3(motion);
    last_dt_ = dt;
  }
  travel_m_ += motion.translation().norm();
  wMc_ = wMc_ * motion;
  reach_m_ = std::max(reach_m_, (wMc_.translation() - start_).norm());
}

std::optional<PoseError> SimulatedPlant::poseError() const { return histvs::poseError(cdMc()); }

}  // namespace histvs::sim
