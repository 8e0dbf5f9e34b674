#include "obj_mesh.hpp"

#include <tiny_obj_loader.h>

#include "histvs/error.hpp"

namespace histvs::sim {

ObjMesh loadObj(const std::string& path) {
  tinyobj::ObjReaderConfig config;
  config.triangulate = true;
  config.vertex_color = false;
  tinyobj::ObjReader reader;
  if (!reader.ParseFromFile(path, config)) detail::fail("Mesh file '", path, "' could not be read: ", reader.Error());
  const tinyobj::attrib_t& attrib = reader.GetAttrib();
  ObjMesh m;
  const std::size_t nv = attrib.vertices.size() / 3;
  m.positions.reserve(nv);
  for (std::size_t i = 0; i < nv; ++i)
    m.positions.emplace_back(attrib.vertices[3 * i], attrib.vertices[3 * i + 1], attrib.vertices[3 * i + 2]);
  bool all_uv = true;
  std::vector<Eigen::Vector2d> uv;
  for (const tinyobj::shape_t& shape : reader.GetShapes()) {
    const auto& idx = shape.mesh.indices;
    for (std::size_t f = 0; f + 2 < idx.size(); f += 3) {
      std::array<unsigned, 3> tri;
      for (int c = 0; c < 3; ++c) {
        const tinyobj::index_t& k = idx[f + c];
        if (k.vertex_index < 0 || static_cast<std::size_t>(k.vertex_index) >= nv)
          detail::fail("Mesh file '", path, "' has a face with an invalid vertex index.");
        tri[c] = static_cast<unsigned>(k.vertex_index);
        if (k.texcoord_index < 0) {
          all_uv = false;
        } else if (all_uv) {
          const std::size_t t = static_cast<std::size_t>(k.texcoord_index);
          if (2 * t + 1 >= attrib.texcoords.size())
            detail::fail("Mesh file '", path, "' has a face with an invalid texture coordinate index.");
          uv.emplace_back(attrib.texcoords[2 * t], attrib.texcoords[2 * t + 1]);
        }
      }
      m.triangles.push_back(tri);
    }
  }
  if (m.triangles.empty()) detail::fail("Mesh file '", path, "' has no faces.");
  if (all_uv) m.corner_uv = std::move(uv);
  return m;
}

}  // namespace histvs::sim
