// ViSP peers, measured on the same images as histvs (built when libvisp-dev
// is found): vpFeatureLuminance buildFrom + interaction, the LM step of ViSP's
// photometricVisualServoing example, and vpImageSimulator::getImage. ViSP
// parallelises with OpenMP: each benchmark sets its thread count
// (omp_set_num_threads, 1 beside the one-thread histvs rows, 2 beside the
// two-thread ones) before it starts.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <string>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/robot/vpImageSimulator.h>
#include <visp3/visual_features/vpFeatureLuminance.h>

#include "bench_images.hpp"

namespace histvs::bench {

namespace {

vpImage<unsigned char> toVisp(const cv::Mat& m) {
  vpImage<unsigned char> I(static_cast<unsigned>(m.rows), static_cast<unsigned>(m.cols));
  for (int v = 0; v < m.rows; ++v)
    for (int u = 0; u < m.cols; ++u) I[v][u] = m.at<std::uint8_t>(v, u);
  return I;
}

vpCameraParameters toVisp(const CameraParameters& c) { return vpCameraParameters(c.px, c.py, c.u0, c.v0); }

void luminance(benchmark::State& state, int w, int h, int threads) {
  omp_set_num_threads(threads);
  const BenchImages& im = benchImages(w, h);
  vpImage<unsigned char> I = toVisp(im.current);
  vpFeatureLuminance s;
  s.init(I.getHeight(), I.getWidth(), 0.8);
  vpCameraParameters cam = toVisp(im.camera);
  s.setCameraParameters(cam);
  vpMatrix L;
  for (auto _ : state) {
    s.buildFrom(I);
    s.interaction(L);
    benchmark::DoNotOptimize(L.data);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

// What the example does per frame after buildFrom: the error and the LM
// step with the interaction and Hessian taken once at the desired image.
void lmStep(benchmark::State& state, int w, int h, int threads) {
  omp_set_num_threads(threads);
  const BenchImages& im = benchImages(w, h);
  vpImage<unsigned char> I = toVisp(im.current), Id = toVisp(im.desired);
  vpCameraParameters cam = toVisp(im.camera);
  vpFeatureLuminance s, sd;
  s.init(I.getHeight(), I.getWidth(), 0.8);
  s.setCameraParameters(cam);
  sd.init(I.getHeight(), I.getWidth(), 0.8);
  sd.setCameraParameters(cam);
  sd.buildFrom(Id);
  s.buildFrom(I);
  vpMatrix Lsd;
  sd.interaction(Lsd);
  const vpMatrix Hsd = Lsd.AtA();
  vpMatrix diagHsd(6, 6);
  diagHsd.eye(6);
  for (unsigned i = 0; i < 6; ++i) diagHsd[i][i] = Hsd[i][i];
  vpColVector error, v;
  const double mu = 0.01, lambda = 30;
  for (auto _ : state) {
    s.error(sd, error);
    const vpMatrix H = ((mu * diagHsd) + Hsd).inverseByLU();
    v = -lambda * (H * Lsd.t() * error);
    benchmark::DoNotOptimize(v.data);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

void imageSimulator(benchmark::State& state, int w, int h, int threads) {
  omp_set_num_threads(threads);
  const BenchImages& im = benchImages(w, h);
  vpImage<unsigned char> texture = toVisp(im.scene.texture);
  vpColVector X[4];
  const double hw = im.scene.width_m / 2, hh = im.scene.height_m / 2;
  const double corners[4][2] = {{-hw, -hh}, {hw, -hh}, {hw, hh}, {-hw, hh}};
  for (int i = 0; i < 4; ++i) {
    X[i].resize(3);
    X[i][0] = corners[i][0];
    X[i][1] = corners[i][1];
    X[i][2] = 0;
  }
  vpImageSimulator sim;
  sim.setInterpolationType(vpImageSimulator::BILINEAR_INTERPOLATION);
  sim.init(texture, X);
  vpImage<unsigned char> I(static_cast<unsigned>(h), static_cast<unsigned>(w), 0);
  const vpCameraParameters cam = toVisp(im.camera);
  const vpHomogeneousMatrix cMo(0.01, -0.02, 0.81, 0.02, 0.01, 0.03);
  for (auto _ : state) {
    sim.setCameraPosition(cMo);
    sim.getImage(I, cam);
    benchmark::DoNotOptimize(I.bitmap);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

bool registerAll() {
  for (auto [w, h] : {std::pair{320, 240}, {640, 480}, {1280, 960}}) {
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    for (int threads : {1, 2}) {
      const std::string t = "/threads:" + std::to_string(threads);
      benchmark::RegisterBenchmark(("peer/visp_luminance/size:" + size + t).c_str(),
                                   [=](benchmark::State& s) { luminance(s, w, h, threads); })
          ->Unit(benchmark::kMicrosecond)
          ->UseRealTime();
      benchmark::RegisterBenchmark(("peer/visp_lm_step/size:" + size + t).c_str(),
                                   [=](benchmark::State& s) { lmStep(s, w, h, threads); })
          ->Unit(benchmark::kMicrosecond)
          ->UseRealTime();
      benchmark::RegisterBenchmark(("peer/visp_image_simulator/size:" + size + t).c_str(),
                                   [=](benchmark::State& s) { imageSimulator(s, w, h, threads); })
          ->Unit(benchmark::kMicrosecond)
          ->UseRealTime();
    }
  }
  return true;
}

const bool registered = registerAll();

}  // namespace

}  // namespace histvs::bench
