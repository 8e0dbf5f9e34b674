// ViSP's photometric visual servoing example driven by vpServo: histvs's
// multiple-histogram feature (vpFeatureHistogramGrid) as any ViSP feature
// brings the camera close, then ViSP's luminance feature finishes, each in
// a vpServo task (eye-in-hand, Gauss-Newton with gain lambda). The switch
// uses image information only: the commanded velocity stayed small.
#include <visp3/visual_features/vpFeatureLuminance.h>
#include <visp3/vs/vpServo.h>

#include <histvs/visp/feature_histogram_grid.hpp>

#include "example_scene.hpp"

int main(int argc, char** argv) {
  ExampleScene scene(argc, argv);
  vpCameraParameters cam = scene.camera();
  vpImage<unsigned char> Id = scene.desired();

  vpFeatureHistogramGrid sId, sI;  // 5 x 5 cos^2 windows, 16 bins, kernel-form Jacobian
  vpFeatureLuminance lId, lI;
  for (vpFeatureHistogramGrid* f : {&sId, &sI}) {
    f->init(Id.getHeight(), Id.getWidth(), scene.depth());
    f->setCameraParameters(cam);
  }
  for (vpFeatureLuminance* f : {&lId, &lI}) {
    f->init(Id.getHeight(), Id.getWidth(), scene.depth());
    f->setCameraParameters(cam);
  }
  sId.buildFrom(Id);
  lId.buildFrom(Id);
  sI.buildFrom(scene.acquire());
  vpServo histogram, luminance;
  histogram.setServo(vpServo::EYEINHAND_CAMERA);
  histogram.setInteractionMatrixType(vpServo::CURRENT);
  histogram.setLambda(10);
  histogram.addFeature(sI, sId);
  luminance.setServo(vpServo::EYEINHAND_CAMERA);
  luminance.setInteractionMatrixType(vpServo::DESIRED);
  luminance.setLambda(10);
  luminance.addFeature(lI, lId);

  int stage = 0, slow = 0;
  while (scene.iterationsLeft() && !(stage == 1 && slow >= 3)) {
    vpImage<unsigned char> I = scene.acquire();
    vpColVector v;
    if (stage == 0) {
      sI.buildFrom(I);
      v = histogram.computeControlLaw();
    } else {
      lI.buildFrom(I);
      v = luminance.computeControlLaw();
    }
    const vpColVector e = stage == 0 ? histogram.getError() : luminance.getError();
    const double t = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]), w = std::sqrt(v[3] * v[3] + v[4] * v[4] + v[5] * v[5]);
    // Stage 0 hands over once |v|/Z and |w| stay below 2e-3 for 5 iterations
    // (histvs's switch rule); stage 1 ends once |v| stays below 1e-5.
    slow = (stage == 0 ? t / scene.depth() < 2e-3 && w < 2e-3 : v.frobeniusNorm() < 1e-5) ? slow + 1 : 0;
    scene.send(v, stage == 0 ? e.sumSquare() : e.sumSquare() / e.getRows(), stage, "running");
    if (stage == 0 && slow >= 5) stage = 1, slow = 0;
  }
  return scene.finish("vpServo: histogram then luminance", {"histogram", "photometric"},
                      stage == 1 && slow >= 3 ? "converged" : "iteration-limit");
}
