// ViSP's photometric example with histvs's whole method swapped in: the
// histogram stage, the photometric finish, the switch and stop rules.
#include <histvs/visp/servo.hpp>

#include "example_scene.hpp"

int main(int argc, char** argv) {
  ExampleScene scene(argc, argv);
  vpCameraParameters cam = scene.camera();
  vpImage<unsigned char> Id = scene.desired();
  histvs::visp::Servo servo(histvs::kDefaultMethod, cam, Id, scene.depth());
  while (scene.iterationsLeft() && !servo.finished()) {
    vpImage<unsigned char> I = scene.acquire();
    const vpColVector v = servo.computeControlLaw(I);
    const histvs::ServoStep& s = servo.lastStep();
    scene.send(v, s.feature_error, s.stage, histvs::toString(s.status));
  }
  return scene.finish(histvs::kDefaultMethod, {"combined", "photometric"}, histvs::toString(servo.lastStep().status));
}
