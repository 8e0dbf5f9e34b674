// histvs's servo in ViSP's own loop: the scene of ViSP's photometric visual
// servoing example (the Klimt photograph on a 0.6 x 0.43 m plane seen by
// vpImageSimulator, a vpSimulatorCamera at 25 Hz, desired camera 1 m away),
// from random offsets of up to 5 cm and 5 deg. Every run must end below
// 0.1 mm and 0.01 deg, judged on the true pose, which the loop knows and
// the servo does not.
// With a delay, the loop applies each velocity that many periods after the
// frame it was computed from, as a real robot does (docs/real-robot.md); the
// servo is not told.
//   visp_servo [runs] [seed] [method] [delay]   (defaults: 12 runs, seed 1, the default method, 0)
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpIoTools.h>
#include <visp3/core/vpThetaUVector.h>
#include <visp3/io/vpImageIo.h>
#include <visp3/robot/vpImageSimulator.h>
#include <visp3/robot/vpSimulatorCamera.h>

#include <histvs/servo.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <random>
#include <string>

namespace {

histvs::GreyView view(const vpImage<unsigned char>& I) {
  return histvs::GreyView(I.bitmap, static_cast<int>(I.getWidth()), static_cast<int>(I.getHeight()));
}

// A displacement drawn uniformly in a ball of translations and in rotation
// angle about a uniformly random axis.
vpHomogeneousMatrix drawOffset(std::mt19937_64& g, double max_t, double max_r) {
  std::uniform_real_distribution<double> u(0, 1);
  auto direction = [&] {
    const double z = 2 * u(g) - 1, phi = 2 * M_PI * u(g), r = std::sqrt(1 - z * z);
    return vpColVector({r * std::cos(phi), r * std::sin(phi), z});
  };
  const vpColVector t = direction() * (max_t * std::cbrt(u(g)));
  const vpColVector axis = direction() * (max_r * u(g));
  return vpHomogeneousMatrix(vpTranslationVector(t[0], t[1], t[2]), vpThetaUVector(axis[0], axis[1], axis[2]));
}

}  // namespace

int main(int argc, char** argv) try {
  const int runs = argc > 1 ? std::atoi(argv[1]) : 12;
  const unsigned long long seed = argc > 2 ? std::strtoull(argv[2], nullptr, 10) : 1;
  const std::string method = argc > 3 ? argv[3] : histvs::kDefaultMethod;
  const int delay = argc > 4 ? std::atoi(argv[4]) : 0;
  if (runs < 1) {
    std::fprintf(stderr, "visp_servo: the run count must be at least 1, got '%s'\n", argv[1]);
    return 2;
  }
  if (delay < 0 || delay > 16) {
    std::fprintf(stderr, "visp_servo: the delay must be 0..16 periods, got '%s'\n", argv[4]);
    return 2;
  }
  std::string images = vpIoTools::getViSPImagesDataPath();
  if (images.empty()) images = "/usr/share/visp-images-data/ViSP-images";
  vpImage<unsigned char> texture;
  vpImageIo::read(texture, vpIoTools::createFilePath(images, "Klimt/Klimt.pgm"));

  vpColVector X[4];
  const double corners[4][2] = {{-0.3, -0.215}, {0.3, -0.215}, {0.3, 0.215}, {-0.3, 0.215}};
  for (int i = 0; i < 4; ++i) X[i] = vpColVector({corners[i][0], corners[i][1], 0.0});
  vpImageSimulator sim;
  sim.setInterpolationType(vpImageSimulator::BILINEAR_INTERPOLATION);
  sim.setCleanPreviousImage(true, vpColor::black);
  sim.init(texture, X);
  const vpCameraParameters cam(870, 870, 160, 120);
  const histvs::CameraParameters camera{cam.get_px(), cam.get_py(), cam.get_u0(), cam.get_v0()};

  vpImage<unsigned char> Id(240, 320, 0), I(240, 320, 0);
  vpHomogeneousMatrix cdMo;
  cdMo[2][3] = 1;
  sim.setCameraPosition(cdMo);
  sim.getImage(Id, cam);

  // The plane is 1 m away at the goal.
  histvs::Servo servo(histvs::method(method), camera, 320, 240);
  std::mt19937_64 g(seed);
  int precise = 0;
  for (int run = 0; run < runs; ++run) {
    const vpHomogeneousMatrix cdMc = drawOffset(g, 0.05, vpMath::rad(5));
    vpHomogeneousMatrix cMo = cdMc.inverse() * cdMo;
    vpSimulatorCamera robot;
    robot.setSamplingTime(0.04);
    robot.setPosition(cMo.inverse());  // wMo is the identity
    servo.setDesired({view(Id), {}, 1.0});
    histvs::ServoStep step;
    std::deque<vpColVector> pending;  // sent, not yet applied
    do {
      sim.setCameraPosition(cMo);
      sim.getImage(I, cam);
      step = servo.step({view(I), {}, 1.0});
      vpColVector v(6);
      for (unsigned i = 0; i < 6; ++i) v[i] = step.velocity[static_cast<int>(i)];
      pending.push_back(v);
      vpColVector applied(6, 0.0);
      if (static_cast<int>(pending.size()) > delay) {
        applied = pending.front();
        pending.pop_front();
      }
      robot.setVelocity(vpRobot::CAMERA_FRAME, applied);
      cMo = robot.getPosition().inverse();
    } while (!step.finished());
    const vpHomogeneousMatrix e0 = cdMc, e = cdMo * cMo.inverse();
    const double t0 = e0.getTranslationVector().frobeniusNorm() * 1e3;
    const double r0 = vpMath::deg(vpThetaUVector(e0.getRotationMatrix()).getTheta());
    const double t = e.getTranslationVector().frobeniusNorm() * 1e3;
    const double r = vpMath::deg(vpThetaUVector(e.getRotationMatrix()).getTheta());
    const bool ok = t < 0.1 && r < 0.01;
    precise += ok;
    std::printf("run %2d: from %5.1f mm %4.2f deg to %.4f mm %.5f deg in %4d iterations (%s, switch at %d) %s\n", run,
                t0, r0, t, r, step.iteration + 1, histvs::toString(step.status).c_str(),
                servo.switchIterations().empty() ? -1 : servo.switchIterations()[0], ok ? "ok" : "NOT PRECISE");
  }
  std::printf("%s, %d period(s) of delay: %d of %d runs below 0.1 mm and 0.01 deg\n", method.c_str(), delay, precise,
              runs);
  return precise == runs ? 0 : 1;
} catch (const std::exception& e) {
  std::fprintf(stderr, "visp_servo: %s\n", e.what());
  return 2;
}
