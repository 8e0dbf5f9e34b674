// Fuzz target: the bytes of an image file -> histvs::sim::loadTexture, and,
// when that decodes a small image (at most 256 x 256), the same file as the
// texture of a one-plane YAML scene (parseScene -> RaycastScene -> a tiny
// ray-cast view, uv and planar mappings) and of the planar renderer.
//
// OpenCV picks the decoder from the bytes, so every codec it was built with
// is reached. histvs::InvalidArgument is the expected error; any other
// exception, crash or sanitizer report is a bug. Set
// OPENCV_IO_MAX_IMAGE_PIXELS (scripts/fuzz does) so that headers announcing
// gigapixel images are refused by OpenCV rather than allocated.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <string>

#include "fuzz_support.hpp"
#include "histvs/error.hpp"
#include "histvs_sim/raycast/raycast_renderer.hpp"
#include "histvs_sim/raycast/raycast_scene.hpp"
#include "histvs_sim/raycast/scene_loader.hpp"
#include "histvs_sim/render/planar_renderer.hpp"
#include "histvs_sim/render/texture.hpp"

namespace {

using namespace histvs;
using namespace histvs::sim;

constexpr int kMaxSceneSide = 256;

void renderScene(const std::string& yaml) {
  const RaycastScene scene(parseScene(yaml, "image-fuzz.yaml", fuzz::workDir().string()), 1);
  Vector6d cMo;
  cMo << 0.01, -0.02, 0.5, 0.1, -0.05, 0.02;
  RaycastOptions options;
  options.threads = 1;
  RaycastRendering r;
  renderRaycast(scene, poseFromVector(cMo), CameraParameters{10, 10, 4, 3}, 8, 6, options, r);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // OpenCV reports undecodable files on std::cerr.
  histvs::fuzz::silenceOutput();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = fuzz::workDir() / "input.img";
  fuzz::writeFile(path, data, size);
  cv::Mat texture;
  if (!HISTVS_FUZZ_EXPECT_INVALID_ARGUMENT("loadTexture", texture = loadTexture(path.string()))) return 0;
  if (texture.type() != CV_8UC1 || texture.cols < 2 || texture.rows < 2) {
    std::fprintf(stderr, "histvs fuzz: loadTexture returned a %d x %d image of type %d, not 8-bit grey >= 2 x 2\n",
                 texture.cols, texture.rows, texture.type());
    std::abort();
  }
  if (texture.cols > kMaxSceneSide || texture.rows > kMaxSceneSide) return 0;

  HISTVS_FUZZ_EXPECT_INVALID_ARGUMENT("the image as a ray-cast texture", {
    renderScene("surfaces:\n  - kind: plane\n    size: [0.4, 0.3]\n"
                "    texture: {kind: image, path: input.img}\n");
    renderScene("surfaces:\n  - kind: plane\n    size: [0.4, 0.3]\n"
                "    texture: {kind: image, path: input.img, mapping: planar, scale: 0.05}\n");
  });
  HISTVS_FUZZ_EXPECT_INVALID_ARGUMENT("the image as a planar texture", {
    PlanarScene scene;
    scene.texture = texture;
    PlanarRenderer renderer(scene);
    Vector6d cMo;
    cMo << 0.01, -0.02, 0.5, 0.1, -0.05, 0.02;
    Rendering r;
    renderer.render(poseFromVector(cMo), CameraParameters{10, 10, 4, 3}, 8, 6, r);
  });
  return 0;
}
