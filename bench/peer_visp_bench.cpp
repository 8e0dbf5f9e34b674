// ViSP peers, measured on the same images as histvs (built when libvisp-dev
// is found): vpFeatureLuminance buildFrom + interaction, the LM step of ViSP's
// photometricVisualServoing example and its whole frame (the MI comparison's
// row), and vpImageSimulator::getImage. ViSP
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

// ViSP's photometricVisualServoing example per frame: the error of the
// current feature against the desired one and the LM step, with the
// interaction and Hessian taken once at the desired image.
class VispPhotometricLoop {
 public:
  explicit VispPhotometricLoop(const BenchImages& im)
      : I_(toVisp(im.current)), cam_(toVisp(im.camera)), diag_hsd_(6, 6) {
    vpImage<unsigned char> Id = toVisp(im.desired);  // buildFrom takes a non-const image
    for (vpFeatureLuminance* f : {&s_, &sd_}) {
      f->init(I_.getHeight(), I_.getWidth(), 0.8);
      f->setCameraParameters(cam_);
    }
    sd_.buildFrom(Id);
    s_.buildFrom(I_);
    sd_.interaction(lsd_);
    hsd_ = lsd_.AtA();
    diag_hsd_.eye(6);
    for (unsigned i = 0; i < 6; ++i) diag_hsd_[i][i] = hsd_[i][i];
  }
  void buildCurrent() { s_.buildFrom(I_); }
  const vpColVector& lmStep() {
    s_.error(sd_, error_);
    const vpMatrix H = ((kMu * diag_hsd_) + hsd_).inverseByLU();
    v_ = -kLambda * (H * lsd_.t() * error_);
    return v_;
  }

 private:
  static constexpr double kMu = 0.01, kLambda = 30;
  vpImage<unsigned char> I_;
  vpCameraParameters cam_;
  vpFeatureLuminance s_, sd_;
  vpMatrix lsd_, hsd_, diag_hsd_;
  vpColVector error_, v_;
};

void lmStep(benchmark::State& state, int w, int h, int threads) {
  omp_set_num_threads(threads);
  VispPhotometricLoop loop(benchImages(w, h));
  for (auto _ : state) benchmark::DoNotOptimize(loop.lmStep().data);
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

// The whole frame (buildFrom, then the step), one thread, beside the MI
// rows of mi_bench.cpp (docs/peers.md).
void photometricFrame(benchmark::State& state, int w, int h) {
  omp_set_num_threads(1);
  VispPhotometricLoop loop(benchImages(w, h));
  for (auto _ : state) {
    loop.buildCurrent();
    benchmark::DoNotOptimize(loop.lmStep().data);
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
  for (auto [w, h] : {std::pair{320, 240}, {640, 480}})
    benchmark::RegisterBenchmark(
        ("mi/peer_visp_photometric_frame/threads:1/size:" + std::to_string(w) + "x" + std::to_string(h)).c_str(),
        [=](benchmark::State& s) { photometricFrame(s, w, h); })
        ->Unit(benchmark::kMicrosecond)
        ->UseRealTime();
  return true;
}

const bool registered = registerAll();

}  // namespace

}  // namespace histvs::bench
