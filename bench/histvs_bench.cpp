// histvs_bench: one Google Benchmark program for every speed claim, with
// fixed names so that runs compare (docs/benchmarks.md, scripts/bench_report).
#include <benchmark/benchmark.h>
#include <malloc.h>

#include <string>

#include "bench_images.hpp"
#include "histvs/control_law.hpp"
#include "histvs/histogram_grid.hpp"
#include "histvs/histogram_servo_feature.hpp"
#include "histvs/matusita.hpp"
#include "histvs/opencv_interop.hpp"
#include "histvs/photometric.hpp"
#include "histvs/photometric_servo_feature.hpp"
#include "histvs/preprocessed_servo_feature.hpp"
#include "histvs/zncc_servo_feature.hpp"
#include "histvs_sim/render/planar_renderer.hpp"
#include "servo_frames.hpp"

namespace histvs::bench {

namespace {

const std::pair<int, int> kSizes[] = {{320, 240}, {640, 480}, {1280, 960}};

std::string sizeName(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// One frame of the histogram feature: histograms, dp/dr, rho and L_rho
// (or the bin residuals and their Jacobian) against the desired image.
void histogramFrame(benchmark::State& state, HistogramGridOptions o, int w, int h, bool bins_law) {
  const BenchImages& im = benchImages(w, h);
  HistogramGrid cur(o, im.camera, w, h), des(o, im.camera, w, h);
  des.compute(greyView(im.desired), 0.8);
  Eigen::VectorXd e;
  RowsX6 L;
  for (auto _ : state) {
    cur.compute(greyView(im.current), 0.8);
    if (bins_law)
      binResiduals(cur, des, e, &L);
    else
      matusita(cur, des, e, &L);
    benchmark::DoNotOptimize(L.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

// The histogram pass alone: histograms and dp/dr of every window
// (HistogramGrid::compute), the work cv::calcHist's one histogram compares
// with.
void histogramPass(benchmark::State& state, HistogramGridOptions o, int w, int h) {
  const BenchImages& im = benchImages(w, h);
  HistogramGrid grid(o, im.camera, w, h);
  for (auto _ : state) {
    grid.compute(greyView(im.current), 0.8);
    benchmark::DoNotOptimize(grid.histogramJacobian().data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

// The same pass on a frame of one grey level (a textureless wall, a
// saturated view): every pixel at the same table row, which the walk sums
// in registers instead of adding pixel by pixel (docs/cost-model.md).
void histogramPassUniform(benchmark::State& state, HistogramGridOptions o, int w, int h) {
  const BenchImages& im = benchImages(w, h);
  HistogramGrid grid(o, im.camera, w, h);
  const cv::Mat uniform(h, w, CV_8UC1, cv::Scalar(128));
  for (auto _ : state) {
    grid.compute(greyView(uniform), 0.8);
    benchmark::DoNotOptimize(grid.histogramJacobian().data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

void photometricFrame(benchmark::State& state, PhotometricOptions o, int w, int h) {
  const BenchImages& im = benchImages(w, h);
  Photometric ph(o, im.camera, w, h);
  ph.setDesired(greyView(im.desired));
  for (auto _ : state) {
    const NormalEquations ne = ph.normalEquations(greyView(im.current), 0.8);
    benchmark::DoNotOptimize(ne.H.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

// The robust photometric feature (Tukey weights on the pixels): the fused
// passes (simd) or the materialised definition (scalar).
void robustPhotometricFrame(benchmark::State& state, PhotometricOptions o, int w, int h) {
  const BenchImages& im = benchImages(w, h);
  PhotometricServoOptions options;
  static_cast<PhotometricOptions&>(options) = o;
  options.robust = true;
  PhotometricServoFeature feature(options, im.camera, w, h);
  feature.setDesired({greyView(im.desired), {}, 0.8});
  for (auto _ : state) {
    const NormalEquations ne = feature.evaluate({greyView(im.current), {}, 0.8});
    benchmark::DoNotOptimize(ne.H.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

// One frame of the ZNCC feature (zero-mean normalised photometric tiles):
// one pass, or with robust weights the two passes of [robust-tile-pixels]
// (the pixel residuals, their median and MAD, the masked second pass) and
// the tiles' Tukey weights.
void znccFrame(benchmark::State& state, Implementation impl, bool robust, int w, int h) {
  const BenchImages& im = benchImages(w, h);
  ZnccServoOptions options;
  options.implementation = impl;
  options.robust = robust;
  ZnccServoFeature feature(options, im.camera, w, h);
  feature.setDesired({greyView(im.desired), {}, 0.8});
  for (auto _ : state) {
    const NormalEquations ne = feature.evaluate({greyView(im.current), {}, 0.8});
    benchmark::DoNotOptimize(ne.H.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

// A feature that does nothing, so that a preprocessed one times its
// preprocessing alone.
class NoFeature : public ServoFeature {
 public:
  void setDesired(const Frame&) override {}
  NormalEquations evaluate(const Frame&) override { return {}; }
  std::string name() const override { return "none"; }
};

// The intensity normalisation of a frame, with its percentiles or with the
// light tracked (docs/derivation.md [light-tracking]). Tracked, the frames
// alternate between the current image and a relit one (gain 1.1 and a
// gradient of 30 grey levels across it), so that every frame is a change
// of light and is undone pixel by pixel: the tracker's worst case.
void preprocessFrame(benchmark::State& state, bool track_light, int w, int h) {
  const BenchImages& im = benchImages(w, h);
  cv::Mat relit(im.current.size(), CV_8UC1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      relit.at<std::uint8_t>(y, x) =
          cv::saturate_cast<std::uint8_t>(1.1 * im.current.at<std::uint8_t>(y, x) + 30.0 * x / w - 15);
  Preprocessing pre;
  pre.normalize = true;
  pre.track_light = track_light;
  PreprocessedServoFeature feature(std::make_unique<NoFeature>(), pre, w, h);
  feature.setDesired({greyView(im.desired), {}, 0.8});
  bool odd = false;
  for (auto _ : state) {
    const NormalEquations ne = feature.evaluate({greyView(odd && track_light ? relit : im.current), {}, 0.8});
    benchmark::DoNotOptimize(ne.H.data());
    odd = !odd;
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

// The photometric passes over the frames of a servo run, in order, as the
// run's photometric stage would see them: the plain pass, the robust pass
// with the error histogram on every frame (fresh), and the robust pass with
// the scale carried from frame to frame (carried; docs/derivation.md
// [robust-scale-check]). One iteration is the whole run; `held` is the
// fraction of frames whose carried scale held.
enum class SequencePass { plain, robust_fresh, robust_carried };

void photometricSequence(benchmark::State& state, const std::string& scenario, SequencePass pass, int threads) {
  const ServoFrames& run = servoFrames(scenario);
  PhotometricOptions o;
  o.threads = threads;
  Photometric ph(o, run.camera, run.desired.cols, run.desired.rows);
  ph.setDesired(greyView(run.desired));
  RobustScaleCarry carry;
  for (auto _ : state) {
    carry = RobustScaleCarry{};
    for (const cv::Mat& frame : run.frames) {
      const NormalEquations ne =
          pass == SequencePass::plain          ? ph.normalEquations(greyView(frame), run.constant_z)
          : pass == SequencePass::robust_fresh ? ph.robustNormalEquations(greyView(frame), run.constant_z)
                                               : ph.robustNormalEquations(greyView(frame), run.constant_z, &carry);
      benchmark::DoNotOptimize(ne.H.data());
    }
  }
  const auto frames = static_cast<double>(run.frames.size());
  state.counters["frames"] = frames;
  state.counters["per_frame"] =
      benchmark::Counter(frames, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  if (pass == SequencePass::robust_carried) state.counters["held"] = static_cast<double>(carry.held) / frames;
}

void renderFrame(benchmark::State& state, int w, int h, int threads) {
  const BenchImages& im = benchImages(w, h);
  Vector6d c;
  c << 0.01, -0.02, 0.81, 0.02, 0.01, 0.03;
  const Pose cMo = poseFromVector(c);
  sim::Rendering r;
  sim::RenderOptions ro;
  ro.threads = threads;
  for (auto _ : state) {
    sim::renderPlanar(im.scene, cMo, im.camera, w, h, ro, r);
    benchmark::DoNotOptimize(r.image.data);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

// One closed-loop iteration as the simulator runs it: render the current
// view, evaluate the default histogram feature (cos2, kernel form, bin
// residuals) and compute the LM velocity; renderer and histogram pass on
// `threads` threads.
void loopIteration(benchmark::State& state, int w, int h, int threads) {
  const BenchImages& im = benchImages(w, h);
  HistogramServoOptions options;
  options.threads = threads;
  HistogramServoFeature feature(options, im.camera, w, h);
  feature.setDesired({greyView(im.desired), {}, 0.8});
  Vector6d c;
  c << 0.01, -0.02, 0.81, 0.02, 0.01, 0.03;
  const Pose cMo = poseFromVector(c);
  sim::Rendering r;
  sim::RenderOptions ro;
  ro.threads = threads;
  const ControlOptions control;
  for (auto _ : state) {
    sim::renderPlanar(im.scene, cMo, im.camera, w, h, ro, r);
    const NormalEquations ne = feature.evaluate({greyView(r.image), {}, 0.8});
    const Vector6d v = velocity(ne.H, ne.g, control);
    benchmark::DoNotOptimize(v.data());
  }
  state.SetItemsProcessed(state.iterations());
}

bool registerAll() {
  for (Implementation impl : {Implementation::scalar, Implementation::simd})
    for (auto [w, h] : kSizes) {
      // The pass alone: the default configuration (cos2 windows, kernel
      // form, 16 bins) and the paper's (Gaussian cells, spline form, 32 bins).
      for (const bool paper : {false, true})
        for (int threads : {1, 2}) {
          HistogramGridOptions o;
          o.implementation = impl;
          o.threads = threads;
          if (paper) {
            o.window = WindowShape::gaussian;
            o.jacobian = JacobianForm::spline;
            o.bins = 32;
          }
          const std::string name = std::string("histogram_pass/") + (paper ? "paper" : "default") + "/impl:" +
                                   toString(impl) + "/size:" + sizeName(w, h) + "/threads:" + std::to_string(threads);
          benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) { histogramPass(s, o, w, h); })
              ->Unit(benchmark::kMicrosecond)
              ->UseRealTime();
          if (!paper && impl == Implementation::simd && threads == 1)
            benchmark::RegisterBenchmark((name + "/content:uniform").c_str(),
                                         [=](benchmark::State& s) { histogramPassUniform(s, o, w, h); })
                ->Unit(benchmark::kMicrosecond)
                ->UseRealTime();
        }
      // The paper's configuration: Gaussian-weighted cells, spline form, rho and L_rho.
      for (int grid : {1, 3, 5, 7})
        for (int bins : {16, 32, 64, 128})
          for (int threads : {1, 2}) {
            HistogramGridOptions o;
            o.implementation = impl;
            o.grid_x = o.grid_y = grid;
            o.bins = bins;
            o.window = WindowShape::gaussian;
            o.jacobian = JacobianForm::spline;
            o.threads = threads;
            const std::string name = std::string("histogram_grid/impl:") + toString(impl) + "/size:" + sizeName(w, h) +
                                     "/grid:" + std::to_string(grid) + "/bins:" + std::to_string(bins) +
                                     "/threads:" + std::to_string(threads);
            benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) { histogramFrame(s, o, w, h, false); })
                ->Unit(benchmark::kMicrosecond)
                ->UseRealTime();
          }
      // Windows and Jacobian forms side by side (bin-residual law, 5 x 5).
      for (int bins : {16, 32})
        for (WindowShape window : {WindowShape::cell, WindowShape::cos2})
          for (JacobianForm form : {JacobianForm::spline, JacobianForm::kernel})
            for (int threads : {1, 2}) {
              HistogramGridOptions o;
              o.implementation = impl;
              o.bins = bins;
              o.window = window;
              o.jacobian = form;
              o.threads = threads;
              const std::string name = std::string("histogram_grid/impl:") + toString(impl) + "/size:" +
                                       sizeName(w, h) + "/grid:5/bins:" + std::to_string(bins) +
                                       "/window:" + toString(window) + "/jacobian:" + toString(form) +
                                       "/threads:" + std::to_string(threads);
              benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) { histogramFrame(s, o, w, h, true); })
                  ->Unit(benchmark::kMicrosecond)
                  ->UseRealTime();
            }
      for (int threads : {1, 2}) {
        PhotometricOptions o;
        o.implementation = impl;
        o.interaction_at_desired = false;
        o.threads = threads;
        const std::string name = std::string("photometric/impl:") + toString(impl) + "/size:" + sizeName(w, h) +
                                 "/threads:" + std::to_string(threads);
        benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) { photometricFrame(s, o, w, h); })
            ->Unit(benchmark::kMicrosecond)
            ->UseRealTime();
        const std::string robust = std::string("photometric_robust/impl:") + toString(impl) +
                                   "/size:" + sizeName(w, h) + "/threads:" + std::to_string(threads);
        benchmark::RegisterBenchmark(robust.c_str(), [=](benchmark::State& s) { robustPhotometricFrame(s, o, w, h); })
            ->Unit(benchmark::kMicrosecond)
            ->UseRealTime();
      }
      for (bool robust : {false, true}) {
        const std::string name = std::string("zncc/impl:") + toString(impl) + "/size:" + sizeName(w, h) +
                                 "/robust:" + (robust ? "1" : "0");
        benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) { znccFrame(s, impl, robust, w, h); })
            ->Unit(benchmark::kMicrosecond)
            ->UseRealTime();
      }
    }
  for (int threads : {1, 2})
    for (const auto& [pass, pass_name] : {std::pair{SequencePass::plain, "plain"},
                                          std::pair{SequencePass::robust_fresh, "robust_fresh"},
                                          std::pair{SequencePass::robust_carried, "robust_carried"}}) {
      const std::string name = std::string("photometric_sequence/scenario:paper-occlusion/pass:") + pass_name +
                               "/impl:simd/threads:" + std::to_string(threads);
      benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) {
        photometricSequence(s, "paper-occlusion", pass, threads);
      })->Unit(benchmark::kMillisecond)->UseRealTime();
    }
  for (auto [w, h] : kSizes)
    for (int threads : {1, 2}) {
      const std::string t = "/threads:" + std::to_string(threads);
      benchmark::RegisterBenchmark(("render/planar/size:" + sizeName(w, h) + t).c_str(),
                                   [=](benchmark::State& s) { renderFrame(s, w, h, threads); })
          ->Unit(benchmark::kMicrosecond)
          ->UseRealTime();
      benchmark::RegisterBenchmark(("loop/iteration/size:" + sizeName(w, h) + t).c_str(),
                                   [=](benchmark::State& s) { loopIteration(s, w, h, threads); })
          ->Unit(benchmark::kMicrosecond)
          ->UseRealTime();
    }
  for (auto [w, h] : kSizes)
    for (bool track : {false, true})
      benchmark::RegisterBenchmark(
          ("preprocess/normalize/size:" + sizeName(w, h) + "/track_light:" + (track ? "1" : "0")).c_str(),
          [=](benchmark::State& s) { preprocessFrame(s, track, w, h); })
          ->Unit(benchmark::kMicrosecond)
          ->UseRealTime();
  return true;
}

const bool registered = registerAll();

}  // namespace

}  // namespace histvs::bench

int main(int argc, char** argv) {
  // glibc serves a large allocation by mmap while it is not smaller than a
  // threshold that rises with the largest such block freed so far. ViSP's LM
  // step allocates 3.7 MB matrices per call, so it took 1.5 ms or 17 ms (page
  // faults) depending on what this process had freed before; fixed thresholds
  // give every benchmark the warm heap a long-running loop has. histvs
  // allocates nothing per frame, so its rows do not move.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
