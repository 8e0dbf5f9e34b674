// Mutual-information servoing's cost per frame (docs/peers.md): the joint-
// histogram and curvature passes (scalar reference and vectorised), the
// whole MI feature per frame, and, on the same images and thread, histvs's
// default histogram feature and its photometric feature. ViSP's
// photometric servo is in peer_visp_bench.cpp.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "bench_images.hpp"
#include "histvs/histogram_servo_feature.hpp"
#include "histvs/mutual_information_servo_feature.hpp"
#include "histvs/opencv_interop.hpp"
#include "histvs/photometric_servo_feature.hpp"
#include "histvs/servo.hpp"
#include "histvs/window_layout.hpp"

namespace histvs::bench {

namespace {

struct PassSetup {
  WindowLayout layout;
  kernels::JointHistogramInput in;
  std::vector<double> table, weights, curvature;

  PassSetup(const BenchImages& im, int w, int h, kernels::JacobianForm form)
      : layout(w, h, 10, 1, 1, form == kernels::JacobianForm::kernel ? WindowShape::cos2 : WindowShape::cell, 0.5) {
    in.current = toKernel(greyView(im.current));
    in.desired = toKernel(greyView(im.desired));
    in.camera = im.camera.intrinsics();
    in.depth.constant_z = 0.8;
    in.form = form;
    in.windows = layout.windows().data();
    in.window_count = layout.count();
    table.assign(kernels::jointTableSize(in), 0.0);
    const int nb = kernels::miBinCount(in.bins);
    weights.assign(static_cast<std::size_t>(nb) * nb, 0.5);
    curvature.assign(kernels::kCurvatureColumns, 0.0);
  }
};

void jointPass(benchmark::State& state, bool simd, kernels::JacobianForm form, int w, int h) {
  PassSetup p(benchImages(w, h), w, h, form);
  for (auto _ : state) {
    if (simd)
      kernels::jointHistogramPass(p.in, p.table.data());
    else
      kernels::jointHistogramPassScalar(p.in, p.table.data());
    benchmark::DoNotOptimize(p.table.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

void curvaturePass(benchmark::State& state, bool simd, int w, int h) {
  PassSetup p(benchImages(w, h), w, h, kernels::JacobianForm::spline);
  for (auto _ : state) {
    if (simd)
      kernels::jointCurvaturePass(p.in, p.weights.data(), p.curvature.data());
    else
      kernels::jointCurvaturePassScalar(p.in, p.weights.data(), p.curvature.data());
    benchmark::DoNotOptimize(p.curvature.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

template <class Feature, class Options>
void featureFrame(benchmark::State& state, const Options& o, int w, int h) {
  const BenchImages& im = benchImages(w, h);
  Feature f(o, im.camera, w, h);
  f.setDesired({greyView(im.desired), {}, 0.8});
  for (auto _ : state) {
    const NormalEquations ne = f.evaluate({greyView(im.current), {}, 0.8});
    benchmark::DoNotOptimize(ne.H.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

// One Servo::step (feature, law, rules) of a method's first or last stage,
// with the rules that would end or switch it turned off.
void servoStep(benchmark::State& state, const std::string& name, bool last, int w, int h) {
  const BenchImages& im = benchImages(w, h);
  Method m = method(name);
  m.stages = {last ? m.stages.back() : m.stages.front()};
  StopRules stop;
  stop.max_iterations = 1 << 30;
  stop.velocity = 0;
  stop.stall_iterations = 0;
  stop.lost_rising_iterations = 0;
  Servo servo(m, im.camera, w, h, stop);
  servo.setDesired({greyView(im.desired), {}, 0.8});
  for (auto _ : state) {
    const ServoStep s = servo.step({greyView(im.current), {}, 0.8});
    benchmark::DoNotOptimize(s.velocity.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

bool registerAll() {
  for (const char* name :
       {"photometric", "kernel-photometric", "robust", "robust-normalized", "mi", "mi-coarse-to-fine", "mi-grid"})
    for (bool last : {false, true})
      benchmark::RegisterBenchmark(("mi/servo_step/method:" + std::string(name) + (last ? "/stage:last" : "/stage:first") +
                                    "/size:320x240")
                                       .c_str(),
                                   [=](benchmark::State& s) { servoStep(s, name, last, 320, 240); })
          ->Unit(benchmark::kMicrosecond)
          ->UseRealTime();
  for (auto [w, h] : {std::pair{320, 240}, {640, 480}}) {
    const std::string size = "/size:" + std::to_string(w) + "x" + std::to_string(h);
    for (bool simd : {false, true}) {
      const std::string impl = simd ? "simd" : "scalar";
      for (kernels::JacobianForm form : {kernels::JacobianForm::spline, kernels::JacobianForm::kernel})
        benchmark::RegisterBenchmark(("mi/joint_pass/" + impl + "/form:" + toString(form) + size).c_str(),
                                     [=](benchmark::State& s) { jointPass(s, simd, form, w, h); })
            ->Unit(benchmark::kMicrosecond)
            ->UseRealTime();
      benchmark::RegisterBenchmark(("mi/curvature_pass/" + impl + size).c_str(),
                                   [=](benchmark::State& s) { curvaturePass(s, simd, w, h); })
          ->Unit(benchmark::kMicrosecond)
          ->UseRealTime();
      for (MiHessian hessian : {MiHessian::desired, MiHessian::current}) {
        MutualInformationServoOptions o;
        o.hessian = hessian;
        o.implementation = simd ? Implementation::simd : Implementation::scalar;
        benchmark::RegisterBenchmark(
            ("mi/feature_frame/" + impl + "/hessian:" + toString(hessian) + size).c_str(),
            [=](benchmark::State& s) { featureFrame<MutualInformationServoFeature>(s, o, w, h); })
            ->Unit(benchmark::kMicrosecond)
            ->UseRealTime();
      }
      HistogramServoOptions ho;
      ho.implementation = simd ? Implementation::simd : Implementation::scalar;
      benchmark::RegisterBenchmark(("mi/histvs_default_frame/" + impl + size).c_str(),
                                   [=](benchmark::State& s) { featureFrame<HistogramServoFeature>(s, ho, w, h); })
          ->Unit(benchmark::kMicrosecond)
          ->UseRealTime();
      PhotometricServoOptions po;
      po.implementation = ho.implementation;
      benchmark::RegisterBenchmark(("mi/histvs_photometric_frame/" + impl + size).c_str(),
                                   [=](benchmark::State& s) { featureFrame<PhotometricServoFeature>(s, po, w, h); })
          ->Unit(benchmark::kMicrosecond)
          ->UseRealTime();
    }
  }
  return true;
}

const bool registered = registerAll();

}  // namespace

}  // namespace histvs::bench
