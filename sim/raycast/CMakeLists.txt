# The Embree ray-cast renderer: scenes of planes, boxes, spheres, reliefs and
# OBJ meshes described in YAML, rendered with exact per-pixel depth and
# object ids. Embree, yaml-cpp and tinyobjloader stay private: the public
# headers only use Eigen, OpenCV and histvs types.
find_package(embree 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(tinyobjloader REQUIRED)

set(src ${CMAKE_CURRENT_SOURCE_DIR}/../src/raycast)
add_library(histvs_raycast STATIC
  ${src}/embree_handles.cpp
  ${src}/scene_description.cpp
  ${src}/scene_loader.cpp
  ${src}/scene_presets.cpp
  ${src}/obj_mesh.cpp
  ${src}/exact_hit.cpp
  ${src}/texture_mapping.cpp
  ${src}/raycast_scene.cpp
  ${src}/raycast_renderer.cpp)
target_include_directories(histvs_raycast PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../include)
target_link_libraries(histvs_raycast
  PUBLIC histvs_sim
  PRIVATE embree yaml-cpp tinyobjloader::tinyobjloader TBB::tbb)
target_compile_options(histvs_raycast PRIVATE ${HISTVS_WARNINGS})
