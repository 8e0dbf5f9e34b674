#include "bench_images.hpp"

#include <map>
#include <mutex>

#include "histvs_sim/render/planar_renderer.hpp"
#include "histvs_sim/render/texture.hpp"

namespace histvs::bench {

const BenchImages& benchImages(int width, int height) {
  static std::mutex m;
  static std::map<std::pair<int, int>, BenchImages> cache;
  std::lock_guard lock(m);
  auto [it, fresh] = cache.try_emplace({width, height});
  BenchImages& b = it->second;
  if (fresh) {
    b.scene.texture = sim::defaultTexture();
    b.scene.width_m = 1.44;
    b.scene.height_m = 1.032;
    const double f = 386.0 * width / 320.0;
    b.camera = {f, f, width / 2.0, height / 2.0};
    Vector6d d, c;
    d << 0, 0, 0.8, 0, 0, 0;
    c << 0.01, -0.02, 0.81, 0.02, 0.01, 0.03;
    sim::Rendering r;
    sim::renderPlanar(b.scene, poseFromVector(d), b.camera, width, height, {}, r);
    b.desired = r.image.clone();
    sim::renderPlanar(b.scene, poseFromVector(c), b.camera, width, height, {}, r);
    b.current = r.image.clone();
    b.depth = r.depth.clone();
  }
  return b;
}

}  // namespace histvs::bench
