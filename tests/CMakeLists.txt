find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(histvs_tests
  pose_test.cpp
  histogram_grid_test.cpp
  derivative_exactness_test.cpp
  fidelity_test.cpp
  photometric_test.cpp
  control_test.cpp
  planar_renderer_test.cpp
  closed_loop_test.cpp
  bad_input_test.cpp
  cli_test.cpp
  depth_mode_test.cpp
  depth_map_io_test.cpp
  occlusion_test.cpp
  depth_study_test.cpp
  robustness_test.cpp
  simd_parity_test.cpp
  study_test.cpp
  kernel_form_test.cpp)
target_link_libraries(histvs_tests PRIVATE histvs_sim GTest::gtest_main)
target_compile_options(histvs_tests PRIVATE ${HISTVS_WARNINGS})
target_compile_definitions(histvs_tests PRIVATE HISTVS_CLI="$<TARGET_FILE:histvs_cli>"
                                               HISTVS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(histvs_tests histvs_cli)
gtest_discover_tests(histvs_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Its own executable: it replaces the global operator new to count allocations.
add_executable(histvs_alloc_tests alloc_test.cpp)
target_link_libraries(histvs_alloc_tests PRIVATE histvs_sim GTest::gtest_main)
target_compile_options(histvs_alloc_tests PRIVATE ${HISTVS_WARNINGS})
gtest_discover_tests(histvs_alloc_tests DISCOVERY_TIMEOUT 60)
