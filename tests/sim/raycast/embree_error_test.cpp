// Embree failures become EmbreeError with Embree's code and message; bad
// input to histvs never reaches Embree.
#include <gtest/gtest.h>

#include "embree_handles.hpp"
#include "histvs/error.hpp"
#include "histvs_sim/raycast/embree_error.hpp"
#include "histvs_sim/raycast/raycast_renderer.hpp"
#include "raycast_test_support.hpp"

namespace histvs::test {
namespace {

TEST(EmbreeErrors, EmbreeFailureCarriesCodeAndMessage) {
  const sim::embree::Device device = sim::embree::newDevice();
  try {
    sim::embree::newGeometry(device, static_cast<RTCGeometryType>(9999));
    FAIL() << "expected EmbreeError";
  } catch (const sim::EmbreeError& e) {
    EXPECT_NE(e.code(), RTC_ERROR_NONE);
    EXPECT_FALSE(e.embreeMessage().empty());
    EXPECT_NE(std::string(e.what()).find("creating a geometry"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(e.embreeMessage()), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.codeName()).rfind("RTC_ERROR_", 0), 0u);
  }
  // The error was consumed: the next checked call succeeds.
  EXPECT_NO_THROW(sim::embree::newScene(device));
}

TEST(EmbreeErrors, BadInputIsInvalidArgument) {
  sim::SceneDescription d;
  sim::Surface s;
  s.kind = sim::SurfaceKind::sphere;
  s.radius_m = -1;
  d.surfaces.push_back(s);
  EXPECT_THROW(sim::RaycastScene{d}, InvalidArgument);

  d.surfaces[0].radius_m = 0.1;
  const sim::RaycastScene scene(d);
  sim::RaycastRendering out;
  const CameraParameters cam{386, 386, 160, 120};
  EXPECT_THROW(sim::renderRaycast(scene, translation(0, 0, 1), cam, 0, 240, {}, out), InvalidArgument);
  EXPECT_THROW(sim::renderRaycast(scene, translation(0, 0, 1), cam, 320, 240, {0, 0, 1}, out), InvalidArgument);
  EXPECT_THROW(sim::renderRaycast(scene, translation(0, 0, 1), cam, 320, 240, {1, 300, 1}, out), InvalidArgument);
  EXPECT_THROW(sim::renderRaycast(scene, translation(0, 0, 1), cam, 320, 240, {1, 0, -1}, out), InvalidArgument);
}

}  // namespace
}  // namespace histvs::test
