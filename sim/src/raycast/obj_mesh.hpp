#pragma once
// Triangles of a Wavefront OBJ file (positions, texture coordinates, faces),
// read with tinyobjloader; polygons are fanned into triangles.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

namespace histvs::sim {

struct ObjMesh {
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::array<unsigned, 3>> triangles;
  // Three per triangle, OBJ convention (v up); empty unless every face has them.
  std::vector<Eigen::Vector2d> corner_uv;
};

// Throws InvalidArgument naming the file when it cannot be read or has no faces.
ObjMesh loadObj(const std::string& path);

}  // namespace histvs::sim
