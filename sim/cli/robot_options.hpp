#pragma once
// The options that set the robot's side of a run (sim/plant/robot_setup.hpp),
// shared by histvs servo and histvs study compare.
#include <CLI/CLI.hpp>
#include <memory>

#include "histvs_sim/plant/robot_setup.hpp"

namespace histvs::cli {

struct RobotArgs {
  sim::RobotSetup setup;
  // --compensate-delay: the servo is told the robot's own delay.
  bool compensate = false;
  // The compound values as given, parsed by resolved() (after parsing, where
  // a bad value is the command's error, not the parser's).
  std::string max_velocity, max_acceleration, principal_point;
  // The set-up with the compound values parsed and --compensate-delay
  // resolved; throws InvalidArgument naming the bad option.
  sim::RobotSetup resolved() const;
};

void addRobotOptions(CLI::App* c, const std::shared_ptr<RobotArgs>& a);

}  // namespace histvs::cli
