find_package(GTest REQUIRED)
include(GoogleTest)
# The Embree-handle test reaches into the renderer's private headers.
find_package(embree 3 REQUIRED)

add_executable(histvs_raycast_tests
  plane_crosscheck_test.cpp
  solid_geometry_test.cpp
  relief_and_mesh_test.cpp
  shading_and_threads_test.cpp
  point_light_test.cpp
  scene_loader_test.cpp
  embree_error_test.cpp)
target_include_directories(histvs_raycast_tests PRIVATE ${PROJECT_SOURCE_DIR}/sim/src/raycast)
target_link_libraries(histvs_raycast_tests PRIVATE histvs_sim embree GTest::gtest_main)
target_compile_options(histvs_raycast_tests PRIVATE ${HISTVS_WARNINGS})
gtest_discover_tests(histvs_raycast_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
