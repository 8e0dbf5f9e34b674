#pragma once
// What the renderer needs of a built scene: the Embree handles, and for each
// geometry the double-precision data that turns Embree's single-precision
// hit into the exact one (depth, texture coordinates, normal).
#include <array>
#include <memory>
#include <opencv2/core/mat.hpp>
#include <optional>
#include <vector>

#include "embree_handles.hpp"
#include "histvs_sim/raycast/raycast_scene.hpp"

namespace histvs::sim {

struct SurfaceData {
  SurfaceKind kind = SurfaceKind::plane;
  int id = 0;
  Pose world_from_surface = Pose::Identity();
  Pose surface_from_world = Pose::Identity();
  // Half extents: plane and heightfield (x, y, 0), box (x, y, z); sphere
  // radius in x.
  Eigen::Vector3d half{0, 0, 0};
  double amplitude = 0;
  double wavenumber = 0;  // 2 pi f
  // Heightfield and mesh triangles in the surface frame.
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<unsigned, 3>> triangles;
  std::vector<Eigen::Vector2d> corner_uv;  // mesh: three per triangle, OBJ convention (v up)
  std::shared_ptr<const cv::Mat> texture;
  // The texture's R, G and B planes, for colour rendering (RaycastOptions::colour).
  std::shared_ptr<const std::array<cv::Mat, 3>> colour;
  TextureMapping mapping = TextureMapping::uv;
  double texels_per_m = 0;  // planar and triplanar: texture width / scale
  Material material;
};

struct RaycastScene::Impl {
  SceneDescription description;
  std::vector<SurfaceData> surfaces;  // indexed by Embree geometry id
  std::optional<DirectionalLight> light;  // towards_light normalised
  std::size_t triangles = 0;
  // Declared last so that the scene is released before the device.
  embree::Device device;
  embree::Scene scene;
};

}  // namespace histvs::sim

namespace histvs::sim {

// The intersection context the renderer passes to Embree: the rays of the
// stream in double precision, indexed by ray id, for the planes' and boxes'
// intersection filter (raycast_scene.cpp). Embree hands the filter the
// context pointer it was given, so the extension follows the base member.
struct ExactRayContext {
  RTCIntersectContext base;
  Eigen::Vector3d origin;             // world frame, shared by every ray
  const Eigen::Vector3d* directions;  // world frame
};

}  // namespace histvs::sim
