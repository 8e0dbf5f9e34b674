// Fuzz target: YAML scene text -> histvs::sim::parseScene -> RaycastScene ->
// one tiny ray-cast view.
//
// parseScene sees every input. A scene that parses is built (Embree, one
// thread) and rendered at 8 x 6 pixels when it is cheap: its image and mesh
// files are the fixtures of the work directory (fuzz_support.hpp), each
// heightfield has at most 64 cells a side, and procedural textures larger
// than 64 pixels a side are shrunk (to 2 + size % 63) before the build, so
// that an execution stays in the milliseconds. histvs::InvalidArgument is
// the expected error; any other exception, crash or sanitizer report is a bug.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "histvs/error.hpp"
#include "histvs_sim/raycast/raycast_renderer.hpp"
#include "histvs_sim/raycast/raycast_scene.hpp"
#include "histvs_sim/raycast/scene_loader.hpp"

namespace {

using namespace histvs;
using namespace histvs::sim;

constexpr std::size_t kMaxSurfaces = 16;
constexpr double kMaxHeightfieldCells = 64;  // a side
constexpr int kMaxTextureSide = 64;

int shrink(int side) { return side > kMaxTextureSide ? 2 + side % (kMaxTextureSide - 1) : side; }

// The description to build, or false when building it would be slow or
// would read files the fuzzer does not control.
bool cheapVersion(SceneDescription& d) {
  if (d.surfaces.size() > kMaxSurfaces) return false;
  for (Surface& s : d.surfaces) {
    if (s.kind == SurfaceKind::heightfield &&
        !(std::max(s.width_m, s.height_m) * s.frequency_per_m * s.cells_per_wavelength <= kMaxHeightfieldCells))
      return false;
    if (s.kind == SurfaceKind::mesh && !fuzz::insideWorkDir(s.mesh_path)) return false;
    if (s.texture.kind == TextureKind::image && !fuzz::insideWorkDir(s.texture.path)) return false;
    s.texture.width = shrink(s.texture.width);
    s.texture.height = shrink(s.texture.height);
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  histvs::fuzz::silenceOutput();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const std::string base_dir = fuzz::workDir().string();
  SceneDescription description;
  if (!HISTVS_FUZZ_EXPECT_INVALID_ARGUMENT("parseScene", description = parseScene(text, "fuzz.yaml", base_dir)))
    return 0;
  if (!cheapVersion(description)) return 0;
  HISTVS_FUZZ_EXPECT_INVALID_ARGUMENT("RaycastScene and renderRaycast", {
    const RaycastScene scene(description, 1);
    Vector6d cMo;
    cMo << 0, 0, 0.8, 0, 0, 0;
    const CameraParameters camera{10, 10, 4, 3};
    RaycastOptions options;
    options.threads = 1;
    RaycastRendering r;
    renderRaycast(scene, poseFromVector(cMo), camera, 8, 6, options, r);
  });
  return 0;
}
