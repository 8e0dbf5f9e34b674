// Throughput of the Embree ray-cast renderer in rays per second: the
// plane-only scene (the planar renderer's case) and a mixed scene (plane,
// box, sphere, relief), at two image sizes, 1 and 4 samples per pixel, on 1
// and 2 threads. With 4 samples (k = 2) every pixel also casts its centre
// ray for depth and id, so a pixel costs 5 rays; items_per_second counts the
// rays actually cast.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>

#include "histvs_sim/raycast/raycast_renderer.hpp"
#include "histvs_sim/raycast/scene_presets.hpp"

namespace {

using namespace histvs;

sim::SceneDescription planeOnly() {
  sim::SceneDescription d;
  sim::Surface plane;
  plane.kind = sim::SurfaceKind::plane;
  plane.width_m = 1.44;
  plane.height_m = 1.032;
  plane.texture = sim::defaultTextureSpec();
  d.surfaces.push_back(plane);
  return d;
}

sim::SceneDescription mixed() {
  sim::PlaneWithObjectOptions o;
  o.object_position_m = {-0.15, 0.05};
  sim::SceneDescription d = sim::planeWithObject(o);
  sim::Surface ball;
  ball.kind = sim::SurfaceKind::sphere;
  ball.id = 2;
  ball.radius_m = 0.1;
  Vector6d p;
  p << 0.2, -0.1, -0.1, 0, 0, 0;
  ball.world_from_surface = poseFromVector(p);
  sim::Surface bumps;
  bumps.kind = sim::SurfaceKind::heightfield;
  bumps.id = 3;
  bumps.width_m = 0.4;
  bumps.height_m = 0.3;
  bumps.amplitude_m = 0.02;
  bumps.frequency_per_m = 8;
  p << 0.15, 0.2, -0.03, 0, 0, 0;
  bumps.world_from_surface = poseFromVector(p);
  bumps.texture.mapping = sim::TextureMapping::planar;
  bumps.texture.scale_m = 0.2;
  d.surfaces.push_back(ball);
  d.surfaces.push_back(bumps);
  return d;
}

// Built once per scene for the whole run: building is not what is measured.
const sim::RaycastScene& scene(bool is_mixed) {
  static const sim::RaycastScene plane_scene(planeOnly());
  static const sim::RaycastScene mixed_scene(mixed());
  return is_mixed ? mixed_scene : plane_scene;
}

void renderRaycast(benchmark::State& state, bool is_mixed, int width, int height, int k, int threads) {
  const sim::RaycastScene& s = scene(is_mixed);
  // The same 45-degree field of view at both sizes, an oblique view at 0.9 m.
  const double scale = width / 320.0;
  const CameraParameters camera{386 * scale, 386 * scale, width / 2.0, height / 2.0};
  Vector6d r;
  r << 0.03, -0.02, 0.9, 0.2, -0.15, 0.05;
  const Pose cMo = poseFromVector(r);
  sim::RaycastRendering out;
  const sim::RaycastOptions options{k, 0, threads};
  for (auto _ : state) {
    sim::renderRaycast(s, cMo, camera, width, height, options, out);
    benchmark::DoNotOptimize(out.image.data);
  }
  state.SetItemsProcessed(state.iterations() * out.rays);
  state.counters["rays_per_pixel"] = static_cast<double>(out.rays) / (static_cast<double>(width) * height);
}

const bool registered = [] {
  for (const bool is_mixed : {false, true})
    for (const auto& [w, h] : {std::pair{320, 240}, std::pair{640, 480}})
      for (const int spp : {1, 4})
        for (const int threads : {1, 2}) {
          const std::string name = std::string("render/raycast/scene:") + (is_mixed ? "mixed" : "plane") +
                                   "/size:" + std::to_string(w) + "x" + std::to_string(h) +
                                   "/spp:" + std::to_string(spp) + "/threads:" + std::to_string(threads);
          const int k = spp == 4 ? 2 : 1;
          benchmark::RegisterBenchmark(name.c_str(), renderRaycast, is_mixed, w, h, k, threads)
              ->Unit(benchmark::kMillisecond)
              ->UseRealTime();
        }
  return true;
}();

}  // namespace
