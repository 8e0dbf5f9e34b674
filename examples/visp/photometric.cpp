// ViSP's photometric visual servoing (Collewet & Marchand), as in ViSP's
// example: the luminance feature, its interaction at the desired image, and
// the Levenberg-Marquardt law (lambda 30, mu 0.01, then 1e-4 from iteration
// 90), until the sum of squared errors falls to 10^4 as in ViSP's example.
// histvs_servo.cpp is this program with histvs swapped in.
#include <visp3/visual_features/vpFeatureLuminance.h>

#include "example_scene.hpp"

int main(int argc, char** argv) {
  ExampleScene scene(argc, argv);
  vpCameraParameters cam = scene.camera();
  vpImage<unsigned char> Id = scene.desired();
  vpFeatureLuminance sId, sI;
  for (vpFeatureLuminance* f : {&sId, &sI}) {
    f->init(Id.getHeight(), Id.getWidth(), scene.depth());
    f->setCameraParameters(cam);
  }
  sId.buildFrom(Id);
  vpMatrix Lsd;
  sId.interaction(Lsd);
  const vpMatrix Hsd = Lsd.AtA();
  vpMatrix diagHsd(6, 6);
  for (unsigned i = 0; i < 6; ++i) diagHsd[i][i] = Hsd[i][i];
  int iteration = 0;
  double error = 1e300;
  while (scene.iterationsLeft() && error > 1e4) {
    vpImage<unsigned char> I = scene.acquire();
    sI.buildFrom(I);
    const vpColVector e = sI.error(sId);
    const double mu = iteration++ < 90 ? 0.01 : 1e-4;
    const vpColVector v = -30 * ((mu * diagHsd + Hsd).inverseByLU() * Lsd.t() * e);
    error = e.sumSquare();
    scene.send(v, error / e.getRows(), 0, "running");
  }
  return scene.finish("photometric", {"photometric"}, error <= 1e4 ? "converged" : "iteration-limit");
}
