// The YAML scene loader: a complete file, and errors that name the file, the
// key and the bad value.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "histvs/error.hpp"
#include "histvs_sim/raycast/raycast_renderer.hpp"
#include "histvs_sim/raycast/scene_loader.hpp"
#include "histvs_sim/render/texture.hpp"
#include "raycast_test_support.hpp"

namespace histvs::test {
namespace {

// The message of the InvalidArgument that loading `path` throws.
std::string loadError(const std::string& path) {
  try {
    sim::loadSceneFile(path);
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  ADD_FAILURE() << "loading " << path << " did not throw";
  return {};
}

void expectMentions(const std::string& message, std::initializer_list<const char*> parts) {
  for (const char* p : parts) EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' not in: " << message;
}

TEST(SceneLoader, ReadsEveryKindAndRenders) {
  const TempDir dir;
  cv::imwrite(dir.path("wall.png"), sim::proceduralTexture(64, 48, 5));
  dir.write("tri.obj", "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nvt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n");
  const std::string yaml = dir.write("scene.yaml", R"(
light:
  towards: [0.3, -0.5, -1]
  ambient: 0.2
surfaces:
  - kind: plane
    name: floor
    size: [1.44, 1.032]
    texture: {kind: image, path: wall.png}
  - kind: box
    id: 5
    pose: [0, 0, -0.1, 0, 0, 0.5]
    size: [0.2, 0.2, 0.2]
    texture: {kind: procedural, seed: 9, width: 128, height: 96, mapping: triplanar, scale: 0.1}
  - kind: sphere
    pose: [0.3, 0.2, -0.05, 0, 0, 0]
    radius: 0.05
  - kind: heightfield
    pose: [-0.4, 0.3, -0.01, 0, 0, 0]
    size: [0.3, 0.2]
    amplitude: 0.005
    frequency: 10
    cells_per_wavelength: 16
    texture: {kind: image, path: wall.png, mapping: planar, scale: 0.3}
  - kind: mesh
    path: tri.obj
    pose: [0.4, -0.3, -0.02, 0, 0, 0]
)");
  const sim::SceneDescription d = sim::loadSceneFile(yaml);
  ASSERT_EQ(d.surfaces.size(), 5u);
  ASSERT_TRUE(d.light.has_value());
  EXPECT_DOUBLE_EQ(d.light->ambient, 0.2);
  EXPECT_EQ(d.surfaces[0].kind, sim::SurfaceKind::plane);
  EXPECT_EQ(d.surfaces[0].name, "floor");
  EXPECT_EQ(d.surfaces[0].id, 0);
  EXPECT_EQ(d.surfaces[0].texture.kind, sim::TextureKind::image);
  EXPECT_EQ(d.surfaces[0].texture.path, dir.path("wall.png"));
  EXPECT_EQ(d.surfaces[1].id, 5);
  EXPECT_DOUBLE_EQ(d.surfaces[1].depth_m, 0.2);
  EXPECT_EQ(d.surfaces[1].texture.mapping, sim::TextureMapping::triplanar);
  EXPECT_EQ(d.surfaces[1].texture.seed, 9u);
  EXPECT_NEAR(d.surfaces[1].world_from_surface.translation().z(), -0.1, 1e-15);
  EXPECT_DOUBLE_EQ(d.surfaces[2].radius_m, 0.05);
  EXPECT_EQ(d.surfaces[2].texture.seed, 3u);  // the default: index + 1
  EXPECT_DOUBLE_EQ(d.surfaces[3].frequency_per_m, 10);
  EXPECT_EQ(d.surfaces[3].cells_per_wavelength, 16);
  EXPECT_DOUBLE_EQ(d.surfaces[3].texture.scale_m, 0.3);
  EXPECT_EQ(d.surfaces[4].mesh_path, dir.path("tri.obj"));

  const sim::RaycastScene scene(d);
  sim::RaycastRendering out;
  sim::renderRaycast(scene, translation(0, 0, 1.0), CameraParameters{386, 386, 160, 120}, 320, 240, {}, out);
  EXPECT_EQ(out.uncovered, 0);
  for (const int id : {0, 2, 3, 4, 5}) EXPECT_GT(cv::countNonZero(out.object_id == id), 10) << "id " << id;
}

TEST(SceneLoader, MissingFileIsNamed) {
  const TempDir dir;
  expectMentions(loadError(dir.path("nowhere.yaml")), {"nowhere.yaml", "does not exist"});
}

TEST(SceneLoader, UnknownSurfaceKindIsNamedWithItsLine) {
  const TempDir dir;
  const std::string yaml = dir.write("kinds.yaml", "surfaces:\n  - kind: plane\n    size: [1, 1]\n  - kind: cube\n");
  expectMentions(loadError(yaml), {"kinds.yaml:4:", "surfaces[1].kind", "'cube'", "plane, box, sphere"});
}

TEST(SceneLoader, NegativeSizeIsNamed) {
  const TempDir dir;
  const std::string yaml = dir.write("neg.yaml", "surfaces:\n  - kind: box\n    size: [0.2, -0.3, 0.1]\n");
  expectMentions(loadError(yaml), {"neg.yaml:3:", "surfaces[0].size[1]", "-0.3", "positive"});
  const std::string r = dir.write("radius.yaml", "surfaces:\n  - {kind: sphere, radius: -2}\n");
  expectMentions(loadError(r), {"radius.yaml:2:", "surfaces[0].radius", "-2"});
}

TEST(SceneLoader, UnreadableTextureIsNamed) {
  const TempDir dir;
  dir.write("garbage.png", "this is not an image");
  const std::string yaml =
      dir.write("tex.yaml", "surfaces:\n  - kind: plane\n    size: [1, 1]\n    texture: {kind: image, path: garbage.png}\n");
  expectMentions(loadError(yaml), {"tex.yaml:4:", "surfaces[0].texture.path", "'garbage.png'", "not an image"});
  const std::string missing =
      dir.write("gone.yaml", "surfaces:\n  - kind: plane\n    size: [1, 1]\n    texture: {kind: image, path: gone.png}\n");
  expectMentions(loadError(missing), {"gone.yaml:4:", "surfaces[0].texture.path", "gone.png", "does not exist"});
}

TEST(SceneLoader, MisspelledOrMisplacedKeysAreErrors) {
  const TempDir dir;
  const std::string typo = dir.write("typo.yaml", "surfaces:\n  - {kind: sphere, radus: 0.1}\n");
  expectMentions(loadError(typo), {"typo.yaml:2:", "unknown key 'radus'", "radius"});
  const std::string scale =
      dir.write("scale.yaml", "surfaces:\n  - {kind: plane, size: [1, 1], texture: {kind: procedural, scale: 2}}\n");
  expectMentions(loadError(scale), {"surfaces[0].texture.scale", "planar and triplanar"});
  const std::string syntax = dir.write("syntax.yaml", "surfaces: [\n");
  expectMentions(loadError(syntax), {"syntax.yaml", "not valid YAML"});
  const std::string number = dir.write("number.yaml", "surfaces:\n  - {kind: sphere, radius: big}\n");
  expectMentions(loadError(number), {"surfaces[0].radius", "'big'"});
}

}  // namespace
}  // namespace histvs::test
