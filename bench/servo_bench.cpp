// What the servo object costs on top of the feature it runs: Servo::step
// (feature, law, switch and stop rules, scene-lost check) against the same
// stage's evaluate() and the stateless velocity law, on the same frame.
// The rules are set so that none fires (a stall ratio of 0 keeps the stall
// bookkeeping running without ending the run), but in servo/to_the_stall.
#include <benchmark/benchmark.h>

#include <climits>

#include "bench_images.hpp"
#include "histvs/control_law.hpp"
#include "histvs/opencv_interop.hpp"
#include "histvs/servo.hpp"

namespace histvs::bench {

namespace {

StopRules neverStopping() {
  StopRules r;
  r.max_iterations = INT_MAX;
  r.stall_ratio = 0;
  return r;
}

Method noSwitch(const std::string& name) {
  Method m = method(name);
  m.switch_rule.translation = m.switch_rule.rotation = 0;
  return m;
}

void featureAndLaw(benchmark::State& state, const std::string& name, int w, int h) {
  const BenchImages& im = benchImages(w, h);
  const Method m = noSwitch(name);
  const std::unique_ptr<ServoFeature> feature = makeFeature(m.stages.front(), im.camera, w, h);
  feature->setDesired({greyView(im.desired), {}, 0.8});
  const Frame current{greyView(im.current), {}, 0.8};
  for (auto _ : state) {
    const NormalEquations ne = feature->evaluate(current);
    const Vector6d v = velocity(ne.H, ne.g, m.control);
    benchmark::DoNotOptimize(v.data());
  }
}

void servoStep(benchmark::State& state, const std::string& name, int w, int h) {
  const BenchImages& im = benchImages(w, h);
  Servo servo(noSwitch(name), im.camera, w, h, neverStopping());
  servo.setDesired({greyView(im.desired), {}, 0.8});
  const Frame current{greyView(im.current), {}, 0.8};
  for (auto _ : state) {
    const ServoStep s = servo.step(current);
    benchmark::DoNotOptimize(s.velocity.data());
  }
  state.counters["stage"] = servo.stage();
}

// From setDesired to the last stage's stall (a stall window of one step, the
// frame never changing), with the roll search (docs/derivation.md
// [roll-search]) or without: the difference is what a stall's search costs,
// once per stall.
void toTheStall(benchmark::State& state, int w, int h, int tries) {
  const BenchImages& im = benchImages(w, h);
  StopRules rules;
  rules.stall_iterations = 1;
  rules.roll_search.tries = tries;
  Servo servo(method(kDefaultMethod), im.camera, w, h, rules);
  const Frame current{greyView(im.current), {}, 0.8};
  int steps = 0;
  for (auto _ : state) {
    servo.setDesired({greyView(im.desired), {}, 0.8});
    ServoStep s;
    for (steps = 0; steps < 16 && s.status != ServoStatus::rolling && !s.finished(); ++steps) s = servo.step(current);
    benchmark::DoNotOptimize(s.velocity.data());
  }
  state.counters["steps"] = steps;
}

void textureCheck(benchmark::State& state, int w, int h) {
  const BenchImages& im = benchImages(w, h);
  for (auto _ : state) benchmark::DoNotOptimize(untexturedFraction(greyView(im.current)));
}

bool registerAll() {
  for (auto [w, h] : {std::pair{320, 240}, std::pair{640, 480}}) {
    const std::string size = std::to_string(w) + "x" + std::to_string(h);
    for (const char* name : {"kernel-photometric", "photometric"}) {
      benchmark::RegisterBenchmark(("servo/feature_and_law/method:" + std::string(name) + "/size:" + size).c_str(),
                                   [=](benchmark::State& s) { featureAndLaw(s, name, w, h); })
          ->Unit(benchmark::kMicrosecond)
          ->UseRealTime();
      benchmark::RegisterBenchmark(("servo/step/method:" + std::string(name) + "/size:" + size).c_str(),
                                   [=](benchmark::State& s) { servoStep(s, name, w, h); })
          ->Unit(benchmark::kMicrosecond)
          ->UseRealTime();
    }
    for (const int tries : {0, 1})
      benchmark::RegisterBenchmark(("servo/to_the_stall/roll_search:" + std::to_string(tries) + "/size:" + size).c_str(),
                                   [=](benchmark::State& s) { toTheStall(s, w, h, tries); })
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
    benchmark::RegisterBenchmark(("servo/texture_check/size:" + size).c_str(),
                                 [=](benchmark::State& s) { textureCheck(s, w, h); })
        ->Unit(benchmark::kMicrosecond)
        ->UseRealTime();
  }
  return true;
}

const bool registered = registerAll();

}  // namespace

}  // namespace histvs::bench
