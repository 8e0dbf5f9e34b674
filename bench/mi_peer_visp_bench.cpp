// ViSP's photometric servo per frame on one thread, beside the MI rows of
// mi_bench.cpp (docs/peers.md): vpFeatureLuminance::buildFrom of the
// current image, its error against the desired feature and the LM step of
// ViSP's photometricVisualServoing example (interaction and Hessian taken
// once at the desired image). ViSP parallelises parts of vpFeatureLuminance
// with OpenMP; omp_set_num_threads(1) pins it, so the row is one core's.
#include <benchmark/benchmark.h>
#include <omp.h>

#include <string>
#include <visp3/core/vpCameraParameters.h>
#include <visp3/core/vpImage.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/visual_features/vpFeatureLuminance.h>

#include "bench_images.hpp"

namespace histvs::bench {

namespace {

vpImage<unsigned char> grey(const cv::Mat& m) {
  vpImage<unsigned char> I(static_cast<unsigned>(m.rows), static_cast<unsigned>(m.cols));
  for (int v = 0; v < m.rows; ++v)
    for (int u = 0; u < m.cols; ++u) I[v][u] = m.at<std::uint8_t>(v, u);
  return I;
}

void photometricFrame(benchmark::State& state, int w, int h) {
  omp_set_num_threads(1);
  const BenchImages& im = benchImages(w, h);
  vpImage<unsigned char> I = grey(im.current), Id = grey(im.desired);
  vpCameraParameters cam(im.camera.px, im.camera.py, im.camera.u0, im.camera.v0);
  vpFeatureLuminance s, sd;
  s.init(I.getHeight(), I.getWidth(), 0.8);
  s.setCameraParameters(cam);
  sd.init(I.getHeight(), I.getWidth(), 0.8);
  sd.setCameraParameters(cam);
  sd.buildFrom(Id);
  vpMatrix Lsd;
  sd.interaction(Lsd);
  const vpMatrix Hsd = Lsd.AtA();
  vpMatrix diagHsd(6, 6);
  diagHsd.eye(6);
  for (unsigned i = 0; i < 6; ++i) diagHsd[i][i] = Hsd[i][i];
  vpColVector error, v;
  const double mu = 0.01, lambda = 30;
  for (auto _ : state) {
    s.buildFrom(I);
    s.error(sd, error);
    const vpMatrix H = ((mu * diagHsd) + Hsd).inverseByLU();
    v = -lambda * (H * Lsd.t() * error);
    benchmark::DoNotOptimize(v.data);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

bool registerAll() {
  for (auto [w, h] : {std::pair{320, 240}, {640, 480}})
    benchmark::RegisterBenchmark(("mi/peer_visp_photometric_frame/threads:1/size:" + std::to_string(w) + "x" +
                                  std::to_string(h))
                                     .c_str(),
                                 [=](benchmark::State& s) { photometricFrame(s, w, h); })
        ->Unit(benchmark::kMicrosecond)
        ->UseRealTime();
  return true;
}

const bool registered = registerAll();

}  // namespace

}  // namespace histvs::bench
