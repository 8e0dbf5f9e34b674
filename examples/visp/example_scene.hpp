#pragma once
// What the three examples share: the scene of ViSP's photometric visual
// servoing example (the Klimt photograph on a 0.6 x 0.43 m plane seen by
// vpImageSimulator, camera (870, 870, 160, 120), 320 x 240, desired camera
// 1 m in front of the plane, a vpSimulatorCamera at 25 Hz), the command
// line, and the report each run writes: trajectory.csv and summary.json in
// histvs's format (so that scripts/plot_run.py draws its figure) and the
// images.
//
//   <example> [--init tx,ty,tz,rx,ry,rz] [--max-iterations N] [--delay D] [--out DIR]
//
// The robot is ViSP's vpSimulatorCamera, which saturates every velocity with
// vpRobot's limits (0.2 m/s, 0.7 rad/s); --delay D applies each velocity D
// periods after the frame it was computed from, as a real robot's camera
// and controller do (docs/real-robot.md), the robot holding still until the
// first one arrives.
//
// A run whose camera has left the workspace (the plane no longer wholly in
// front of it) ends there, reported as "left-workspace".
//
// --init is the initial camera in the desired camera's frame (c*Mc, metres
// and degrees); the default is ViSP's example pose, cMo = (0, 0, 1.2 m,
// 15, -5, 20 deg).
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/robot/vpImageSimulator.h>
#include <visp3/robot/vpSimulatorCamera.h>

#include <deque>
#include <string>
#include <vector>

class ExampleScene {
 public:
  // Exits with code 2 and a message on a bad command line.
  ExampleScene(int argc, char** argv);

  // The current image at the robot's pose.
  const vpImage<unsigned char>& acquire();
  // Sends the velocity for one sampling period and records the iteration.
  void send(const vpColVector& v, double feature_error, int stage, const std::string& status);
  // False once max_iterations are done, or once the camera has left the
  // workspace (a corner of the plane behind it, where vpImageSimulator
  // would crash).
  bool iterationsLeft() const { return static_cast<int>(rows_.size()) < max_iterations_ && !left_; }
  bool leftWorkspace() const { return left_; }
  // Writes the report; returns 0 when the run ended below 1 mm and 0.1 deg
  // (judged on the true pose, which the servo never sees), 1 otherwise.
  int finish(const std::string& method, const std::vector<std::string>& stages, const std::string& termination);

  const vpImage<unsigned char>& desired() const { return Id_; }
  const vpCameraParameters& camera() const { return cam_; }
  double depth() const { return 1.0; }

 private:
  struct Row {
    vpColVector v;
    double feature_error;
    double translation_m, rotation_deg;
    int stage;
    std::string status;
  };
  std::pair<double, double> poseError() const;

  vpImageSimulator sim_;
  vpCameraParameters cam_{870, 870, 160, 120};
  vpHomogeneousMatrix cdMo_, cMo_;
  vpSimulatorCamera robot_;
  vpImage<unsigned char> Id_, I_, initial_;
  int max_iterations_ = 1500;
  int delay_ = 0;
  std::deque<vpColVector> pending_;  // sent, not yet applied
  bool left_ = false;
  vpColVector corners_[4];
  std::string out_;
  std::vector<Row> rows_;
};
