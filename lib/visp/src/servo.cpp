#include "histvs/visp/servo.hpp"

#include "histvs/error.hpp"
#include "histvs/visp/conversions.hpp"

namespace histvs::visp {

Servo::Servo(const std::string& name, const vpCameraParameters& cam, const vpImage<unsigned char>& desired, double Z,
             const StopRules& stop, const RobotModel& robot)
    : Servo(method(name), cam, desired, Z, stop, robot) {}

Servo::Servo(const Method& m, const vpCameraParameters& cam, const vpImage<unsigned char>& desired, double Z,
             const StopRules& stop, const RobotModel& robot)
    : servo_(m, cameraParameters(cam), static_cast<int>(desired.getWidth()), static_cast<int>(desired.getHeight()),
             stop, robot),
      height_(desired.getHeight()),
      width_(desired.getWidth()),
      Z_(Z) {
  setDesired(desired, Z);
}

void Servo::setDesired(const vpImage<unsigned char>& desired, double Z) {
  if (desired.getHeight() != height_ || desired.getWidth() != width_)
    detail::fail("The desired image is ", desired.getWidth(), " x ", desired.getHeight(), "; this servo was made for ",
                 width_, " x ", height_, ".");
  Z_ = Z;
  servo_.setDesired({view(desired), {}, Z});
  last_ = {};
}

vpColVector Servo::run(const Frame& frame) {
  if (frame.image.width != static_cast<int>(width_) || frame.image.height != static_cast<int>(height_))
    detail::fail("The image is ", frame.image.width, " x ", frame.image.height, "; this servo was made for ", width_,
                 " x ", height_, ".");
  last_ = servo_.step(frame);
  return toVisp(last_.velocity);
}

vpColVector Servo::computeControlLaw(const vpImage<unsigned char>& I) { return run({view(I), {}, Z_}); }

vpColVector Servo::computeControlLaw(const vpImage<unsigned char>& I, const vpImage<float>& depth) {
  return run({view(I), depthView(depth), Z_});
}

}  // namespace histvs::visp
