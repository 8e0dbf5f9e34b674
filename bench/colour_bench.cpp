// The colour and orientation features beside the intensity pass, one frame
// each (the feature's normal equations against the desired frame), on the
// paper-6dof view of the colour Klimt: names carry feature:intensity,
// feature:colour (per channel and chromaticity, and the chromaticity
// conversion on its own) and feature:orientation, so that the cost per
// channel reads against the intensity pass (docs/multicue.md).
#include <benchmark/benchmark.h>

#include <map>
#include <mutex>
#include <string>

#include "histvs/colour_servo_feature.hpp"
#include "histvs/histogram_servo_feature.hpp"
#include "histvs/opencv_interop.hpp"
#include "histvs/orientation_servo_feature.hpp"
#include "histvs_kernels/chromaticity.hpp"
#include "histvs_sim/render/planar_renderer.hpp"
#include "histvs_sim/render/texture.hpp"

namespace histvs::bench {

namespace {

struct ColourImages {
  CameraParameters camera;
  sim::Rendering desired, current;
};

// The desired view and one a little away, as bench_images.cpp draws the grey ones.
const ColourImages& colourImages(int width, int height) {
  static std::mutex m;
  static std::map<std::pair<int, int>, ColourImages> cache;
  std::lock_guard lock(m);
  auto [it, fresh] = cache.try_emplace({width, height});
  ColourImages& b = it->second;
  if (fresh) {
    sim::PlanarScene scene;
    scene.colour = sim::defaultColourTexture();
    sim::lumaOf(scene.colour, scene.texture);
    scene.width_m = 1.44;
    scene.height_m = 1.032;
    const double f = 386.0 * width / 320.0;
    b.camera = {f, f, width / 2.0, height / 2.0};
    Vector6d d, c;
    d << 0, 0, 0.8, 0, 0, 0;
    c << 0.01, -0.02, 0.81, 0.02, 0.01, 0.03;
    sim::renderPlanar(scene, poseFromVector(d), b.camera, width, height, {}, b.desired);
    sim::renderPlanar(scene, poseFromVector(c), b.camera, width, height, {}, b.current);
  }
  return b;
}

Frame frameOf(const sim::Rendering& r) {
  Frame f{greyView(r.image), {}, 0.8};
  for (std::size_t c = 0; c < 3; ++c) f.colour[c] = greyView(r.colour[c]);
  return f;
}

void featureFrame(benchmark::State& state, ServoFeature& feature, const ColourImages& im, int w, int h) {
  feature.setDesired(frameOf(im.desired));
  const Frame current = frameOf(im.current);
  for (auto _ : state) {
    const NormalEquations ne = feature.evaluate(current);
    benchmark::DoNotOptimize(ne.H.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

void chromaticityPass(benchmark::State& state, kernels::ChromaticitySpace space, bool simd, int w, int h) {
  const ColourImages& im = colourImages(w, h);
  const kernels::ColourImage in{im.current.colour[0].data, im.current.colour[1].data, im.current.colour[2].data,
                                w, h, static_cast<std::ptrdiff_t>(im.current.colour[0].step1())};
  std::vector<std::uint8_t> a(static_cast<std::size_t>(w) * h), b(a.size());
  for (auto _ : state) {
    if (simd)
      kernels::chromaticity(in, space, a.data(), b.data(), w);
    else
      kernels::chromaticityScalar(in, space, a.data(), b.data(), w);
    benchmark::DoNotOptimize(a.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<long>(w) * h);
}

std::string sizeName(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

const bool registered = [] {
  for (auto [w, h] : {std::pair{320, 240}, std::pair{640, 480}})
    for (Implementation impl : {Implementation::simd, Implementation::scalar}) {
      const std::string tail = "/impl:" + toString(impl) + "/size:" + sizeName(w, h);
      benchmark::RegisterBenchmark(("feature:intensity/bins:16" + tail).c_str(), [=](benchmark::State& s) {
        const ColourImages& im = colourImages(w, h);
        HistogramServoOptions o;
        o.implementation = impl;
        HistogramServoFeature f(o, im.camera, w, h);
        featureFrame(s, f, im, w, h);
      })->Unit(benchmark::kMicrosecond);
      for (ColourSpace space : {ColourSpace::rgb, ColourSpace::rg_chromaticity, ColourSpace::hue_saturation})
        benchmark::RegisterBenchmark(("feature:colour/space:" + toString(space) + "/bins:16" + tail).c_str(),
                                     [=](benchmark::State& s) {
                                       const ColourImages& im = colourImages(w, h);
                                       ColourServoOptions o;
                                       o.space = space;
                                       o.implementation = impl;
                                       ColourServoFeature f(o, im.camera, w, h);
                                       featureFrame(s, f, im, w, h);
                                     })
            ->Unit(benchmark::kMicrosecond);
      for (kernels::ChromaticitySpace space : {kernels::ChromaticitySpace::rg, kernels::ChromaticitySpace::hs})
        benchmark::RegisterBenchmark(
            ("feature:colour/pass:chromaticity/space:" +
             std::string(space == kernels::ChromaticitySpace::rg ? "rg" : "hs") + tail)
                .c_str(),
            [=](benchmark::State& s) { chromaticityPass(s, space, impl == Implementation::simd, w, h); })
            ->Unit(benchmark::kMicrosecond);
      benchmark::RegisterBenchmark(("feature:orientation/bins:12" + tail).c_str(), [=](benchmark::State& s) {
        const ColourImages& im = colourImages(w, h);
        OrientationServoOptions o;
        o.implementation = impl;
        OrientationServoFeature f(o, im.camera, w, h);
        featureFrame(s, f, im, w, h);
      })->Unit(benchmark::kMicrosecond);
    }
  return true;
}();

}  // namespace

}  // namespace histvs::bench
