#pragma once
// The robot the simulated camera rides on, with what a real one does to the
// velocities it is sent (docs/real-robot.md): it starts to apply each one
// some periods after the frame it was computed from was taken, saturates it
// and bounds its changes as vpRobot does, tracks it with a relative error,
// and its control period jitters. With the default options it applies each
// velocity at once and exactly, for the period it is given: the ideal plant.
#include <deque>
#include <random>

#include "histvs/robot_model.hpp"

namespace histvs::sim {

struct RobotOptions {
  // Periods from a frame to the start of the velocity computed from it (fractions allowed).
  double delay_frames = 0;
  VelocityLimits limits;
  // The applied velocity is each component of the command times (1 + s n),
  // n standard normal, drawn for every command (0: exact).
  double actuation_noise = 0;
  // Each period lasts dt (1 + j u), u uniform in [-1, 1] (0: exact).
  double period_jitter = 0;
  unsigned long long seed = 1;

  bool ideal() const;
  // Throws InvalidArgument naming the first bad field.
  void validate() const;
};

class SimulatedRobot {
 public:
  explicit SimulatedRobot(const RobotOptions& options = {});

  // Takes the velocity computed from the frame just taken and runs until the
  // next frame: returns the camera's displacement over that period (its pose
  // at the end in its frame at the start), piecewise exp(v t) of the
  // velocities that apply in turn (docs/derivation.md [integration]).
  Pose advance(const Vector6d& command, double dt);
  // The velocity being applied now, and the time since the first frame.
  const Vector6d& applied() const { return applied_; }
  double time() const { return now_; }
  const RobotOptions& options() const { return options_; }

 private:
  struct Command {
    double start;  // seconds since the first frame
    Vector6d velocity;
  };
  RobotOptions options_;
  std::mt19937_64 rng_;
  std::deque<Command> queue_;  // sent, not yet applying, in order
  Vector6d applied_ = Vector6d::Zero();
  Vector6d tracked_ = Vector6d::Zero();  // applied_ before the tracking error
  double now_ = 0;
};

}  // namespace histvs::sim
