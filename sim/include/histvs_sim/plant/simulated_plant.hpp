#pragma once
// A free-flying camera in front of a scene (docs/derivation.md [integration]), planar or not: the
// plant the servo loop drives in simulation. It integrates the velocity with the
// SE(3) exponential, wMc <- wMc exp(v dt), renders the image and exact depth
// at each pose, and knows the true pose error c*Mc.
#include "histvs/servo_loop.hpp"
#include <memory>

#include "histvs_sim/plant/perturbation.hpp"
#include "histvs_sim/plant/simulated_robot.hpp"
#include "histvs_sim/render/scene_renderer.hpp"

namespace histvs::sim {

// Depth +inf where the renderer saw nothing (it writes 0 there, which the
// depth modes would read as a sensor's hole): nothing there, as far as
// motion goes (docs/derivation.md [no-surface-depth]).
void markNothingSeen(Rendering& r);

class SimulatedPlant : public Plant {
 public:
  // cdMo: the desired camera's pose of the scene; cdMc: the initial camera
  // in the desired camera frame. constant_z is the depth that frames report
  // for features that assume one.
  SimulatedPlant(std::unique_ptr<SceneRenderer> renderer, const CameraParameters& camera, int width, int height,
                 const Pose& cdMo, const Pose& cdMc, double constant_z);

  // The frame at the current pose, perturbed as set (the n-th call is
  // iteration n); where the view sees nothing, the depth map holds +inf.
  // Under motion blur its image averages the sub-frames (blurredImage), its
  // depth is the current pose's.
  Frame observe() override;
  // Occluder, lighting, noise and blur for the frames observe() returns from
  // now on, and the illumination of every render (renderAt too): a point
  // light whose reference distance is 0 takes the desired camera's distance
  // to the scene's origin ([falloff]); the shadow disc falls from its start
  // iteration on.
  void setPerturbations(const Perturbations& p);
  // The robot that applies the velocities from now on (ideal by default).
  void setRobot(const RobotOptions& r);
  // The robot moves the camera for dt (its period, jittered if it jitters).
  void actuate(const Vector6d& v, double dt) override;
  std::optional<PoseError> poseError() const override;

  Pose cMo() const { return wMc_.inverse(); }
  Pose cdMc() const { return cdMo_ * wMc_; }
  // The length of the camera centre's path so far, period by period (m).
  double travel() const { return travel_m_; }
  // The farthest the camera centre has been from where it started (m).
  double reach() const { return reach_m_; }
  const SimulatedRobot& robot() const { return robot_; }
  // The image and depth at an arbitrary pose, with this plant's scene and
  // camera. A pixel that sees nothing shows the renderer's uniform
  // background and has depth +inf: nothing there, as far as motion goes
  // (docs/derivation.md [no-surface-depth]).
  const Rendering& renderAt(const Pose& cMo);
  const Rendering& last() const { return rendering_; }
  // What a shutter open for `blur.exposure_s` before now records
  // ([motion-blur]): the average, rounded, of `blur.subframes` renders at
  // wMc exp(-xi tau_j / dt), tau_j = T (1 - (j + 1/2) / k), with xi the log
  // of the camera's last motion over its period dt (zero before the first).
  // Written to `out` (its colour planes for a colour scene, the image their
  // luma).
  void blurredImage(const MotionBlur& blur, Rendering& out);
  const SceneRenderer& renderer() const { return *renderer_; }

 private:
  std::unique_ptr<SceneRenderer> renderer_;
  CameraParameters camera_;
  int width_, height_;
  Pose cdMo_;
  Pose wMc_;  // world = object frame
  Eigen::Vector3d start_;  // the camera centre at the start, in the world
  double constant_z_;
  Rendering rendering_;
  Perturbations perturbations_;
  SimulatedRobot robot_;
  double travel_m_ = 0;
  double reach_m_ = 0;
  cv::Mat occluder_face_;
  int frames_ = 0;
  // The log of the last period's motion and the period (blur).
  Vector6d last_motion_ = Vector6d::Zero();
  double last_dt_ = 0;
  Rendering subframe_, blurred_;
  // Gives the renderer the illumination of frame `frames_`.
  void illuminate();
};

}  // namespace histvs::sim
