#pragma once
// histvs's whole method in a ViSP loop: the servo object (histvs/servo.hpp)
// behind ViSP's types. Where ViSP's photometric example builds its
// vpFeatureLuminance, its interaction and its LM law, a program keeps one
// of these and asks it for the velocity:
//
//   histvs::visp::Servo servo(histvs::kDefaultMethod, cam, Id, Z);
//   do {
//     sim.getImage(I, cam);
//     robot.setVelocity(vpRobot::CAMERA_FRAME, servo.computeControlLaw(I));
//   } while (!servo.finished());
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpColVector.h>
#include <visp3/core/vpImage.h>

#include <string>

#include "histvs/servo.hpp"

namespace histvs::visp {

class Servo {
 public:
  // A named method (histvs::methodNames()) or a Method value, the camera,
  // and the desired image with its constant depth Z; `robot` is what the
  // servo knows of the robot (histvs/robot_model.hpp: its period, the delay
  // to compensate, the limits to keep within, e.g. VelocityLimits::visp()
  // for a vpRobot's defaults).
  Servo(const std::string& method, const vpCameraParameters& cam, const vpImage<unsigned char>& desired, double Z,
        const StopRules& stop = {}, const RobotModel& robot = {});
  Servo(const Method& method, const vpCameraParameters& cam, const vpImage<unsigned char>& desired, double Z,
        const StopRules& stop = {}, const RobotModel& robot = {});

  // A new goal; the servo starts again from its first stage.
  void setDesired(const vpImage<unsigned char>& desired, double Z);
  // The camera velocity (v, w) to send in the camera frame, zero once the
  // servo has stopped. Throws histvs::InvalidArgument after the end (call
  // setDesired to servo again) or on an image of another size.
  vpColVector computeControlLaw(const vpImage<unsigned char>& I);
  // The same with a per-pixel depth map (metres), for methods whose stages
  // use one (histvs::setDepthMode).
  vpColVector computeControlLaw(const vpImage<unsigned char>& I, const vpImage<float>& depth);

  bool finished() const { return servo_.finished(); }
  // The last step: status, its sentence, feature error, stage, iteration.
  const ServoStep& lastStep() const { return last_; }
  histvs::Servo& servo() { return servo_; }
  const histvs::Servo& servo() const { return servo_; }

 private:
  vpColVector run(const Frame& frame);

  histvs::Servo servo_;
  unsigned int height_, width_;
  double Z_;
  ServoStep last_;
};

}  // namespace histvs::visp
