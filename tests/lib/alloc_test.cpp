// No heap allocation per frame once a feature has seen its configuration:
// every operator new is counted (this executable replaces the global one),
// and a frame after the first must not add to the count.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "histvs/histogram_servo_feature.hpp"
#include "histvs/mutual_information_servo_feature.hpp"
#include "histvs/photometric_servo_feature.hpp"
#include "histvs/preprocessed_servo_feature.hpp"
#include "histvs/servo.hpp"
#include "histvs/zncc_servo_feature.hpp"
#include "planar_view.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

// Out of line, every one: inlined into a container's code, malloc meets a
// sized operator delete there, a false -Wmismatched-new-delete.
[[gnu::noinline]] void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t n) { return operator new(n); }
[[gnu::noinline]] void* operator new(std::size_t n, std::align_val_t a) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const std::size_t al = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(al, (n + al - 1) / al * al)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

using namespace histvs;

namespace {

template <class Feature>
long allocationsPerFrame(Feature& feature, const Frame& a, const Frame& b) {
  feature.evaluate(a);  // the first call with this configuration may allocate
  const long before = g_allocations.load();
  for (int i = 0; i < 5; ++i) {
    const NormalEquations ne = feature.evaluate(i % 2 ? a : b);
    EXPECT_TRUE(ne.H.allFinite());
  }
  return g_allocations.load() - before;
}

}  // namespace

TEST(Allocation, HistogramFeatureAllocatesNothingPerFrame) {
  const test::View view = test::paperView(test::Texture::klimt);
  const test::Image des = view.image(), cur = view.image(poseFromVector(Vector6d::Constant(0.002)));
  test::DepthImage depth(320, 240, 0.8f);
  for (JacobianForm form : {JacobianForm::spline, JacobianForm::kernel})
    for (HistogramLaw law : {HistogramLaw::rho, HistogramLaw::bins})
      for (int threads : {1, 2})
        for (DepthMode mode : {DepthMode::constant, DepthMode::exact, DepthMode::desired}) {
          HistogramServoOptions o;
          o.jacobian = form;
          o.threads = threads;
          o.law = law;
          o.depth = mode;
          const long at_start = g_allocations.load();
          HistogramServoFeature f(o, view.camera, 320, 240);
          ASSERT_GT(g_allocations.load(), at_start) << "the counting operator new is not in use";
          f.setDesired({greyView(des), depthView(depth), 0.8});
          EXPECT_EQ(allocationsPerFrame(f, Frame{greyView(cur), depthView(depth), 0.8}, Frame{greyView(des), depthView(depth), 0.8}), 0)
              << toString(form) << " " << toString(law) << " threads " << threads << " depth " << toString(mode);
        }
}

TEST(Allocation, PhotometricFeatureAllocatesNothingPerFrame) {
  const test::View view = test::paperView(test::Texture::klimt);
  const test::Image des = view.image(), cur = view.image(poseFromVector(Vector6d::Constant(0.002)));
  for (int threads : {1, 2})
    for (bool at_desired : {true, false})
      for (bool robust : {false, true}) {
        PhotometricServoOptions o;
        o.threads = threads;
        o.interaction_at_desired = at_desired;
        o.robust = robust;
        PhotometricServoFeature f(o, view.camera, 320, 240);
        f.setDesired({greyView(des), {}, 0.8});
        EXPECT_EQ(allocationsPerFrame(f, Frame{greyView(cur), {}, 0.8}, Frame{greyView(des), {}, 0.8}), 0)
            << "threads " << threads << " robust " << robust;
      }
}

TEST(Allocation, RobustAndPreprocessedHistogramFeaturesAllocateNothingPerFrame) {
  const test::View view = test::paperView(test::Texture::klimt);
  const test::Image des = view.image(), cur = view.image(poseFromVector(Vector6d::Constant(0.002)));
  HistogramServoOptions o;
  o.robust = true;
  for (const Preprocessing& p : {Preprocessing{0, false}, Preprocessing{3, false}, Preprocessing{2, true}}) {
    std::unique_ptr<ServoFeature> f = std::make_unique<HistogramServoFeature>(o, view.camera, 320, 240);
    if (p.any()) f = std::make_unique<PreprocessedServoFeature>(std::move(f), p, 320, 240);
    f->setDesired({greyView(des), {}, 0.8});
    EXPECT_EQ(allocationsPerFrame(*f, Frame{greyView(cur), {}, 0.8}, Frame{greyView(des), {}, 0.8}), 0)
        << "blur " << p.blur_sigma << " normalize " << p.normalize;
  }
}

TEST(Allocation, ZnccFeatureAllocatesNothingPerFrameRobustOrNot) {
  const test::View view = test::paperView(test::Texture::klimt);
  const test::Image des = view.image(), cur = view.image(poseFromVector(Vector6d::Constant(0.002)));
  for (bool robust : {false, true}) {
    ZnccServoOptions o;
    o.robust = robust;
    ZnccServoFeature f(o, view.camera, 320, 240);
    f.setDesired({greyView(des), {}, 0.8});
    EXPECT_EQ(allocationsPerFrame(f, Frame{greyView(cur), {}, 0.8}, Frame{greyView(des), {}, 0.8}), 0)
        << "robust " << robust;
  }
}

TEST(Allocation, MutualInformationFeatureAllocatesNothingPerFrame) {
  const test::View view = test::paperView(test::Texture::klimt);
  const test::Image des = view.image(), cur = view.image(poseFromVector(Vector6d::Constant(0.002)));
  test::DepthImage depth(320, 240, 0.8f);
  for (JacobianForm form : {JacobianForm::spline, JacobianForm::kernel})
    for (MiHessian hessian : {MiHessian::desired, MiHessian::current})
      for (Implementation impl : {Implementation::simd, Implementation::scalar})
        for (DepthMode mode : {DepthMode::constant, DepthMode::exact}) {
          MutualInformationServoOptions o;
          o.jacobian = form;
          o.window = form == JacobianForm::kernel ? WindowShape::cos2 : WindowShape::cell;
          o.grid_x = o.grid_y = form == JacobianForm::kernel ? 3 : 1;
          o.hessian = hessian;
          o.implementation = impl;
          o.depth = mode;
          MutualInformationServoFeature f(o, view.camera, 320, 240);
          f.setDesired({greyView(des), depthView(depth), 0.8});
          EXPECT_EQ(allocationsPerFrame(f, Frame{greyView(cur), depthView(depth), 0.8},
                                        Frame{greyView(des), depthView(depth), 0.8}),
                    0)
              << toString(form) << " " << toString(hessian) << " " << toString(impl) << " " << toString(mode);
        }
}

TEST(Allocation, ServoStepAllocatesNothingPerFrame) {
  const test::View view = test::paperView(test::Texture::klimt);
  const test::Image des = view.image(), cur = view.image(poseFromVector(Vector6d::Constant(0.004)));
  for (const char* name : {"kernel-photometric", "photometric", "robust", "coarse-to-fine", "mi", "mi-coarse-to-fine"}) {
    Servo servo(method(name), view.camera, 320, 240);
    servo.setDesired({greyView(des), {}, 0.8});
    servo.step({greyView(cur), {}, 0.8});  // the first call with this configuration may allocate
    const long before = g_allocations.load();
    for (int i = 0; i < 4; ++i) {
      const ServoStep s = servo.step({greyView(cur), {}, 0.8});
      EXPECT_EQ(s.status, ServoStatus::running) << name << ": " << s.message;
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << name;
  }
}
