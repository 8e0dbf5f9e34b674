# Vectorised kernels against their scalar references, on every compiled
# SIMD target the CPU runs.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(histvs_kernel_tests
  depth_edges_test.cpp
  histogram_pass_simd_test.cpp
  photometric_pass_simd_test.cpp
  tile_range_simd_test.cpp
  zncc_pass_simd_test.cpp
  orientation_pass_simd_test.cpp
  chromaticity_simd_test.cpp
  texture_sampling_simd_test.cpp
  joint_histogram_simd_test.cpp)
target_link_libraries(histvs_kernel_tests PRIVATE histvs::kernels GTest::gtest_main)
target_compile_options(histvs_kernel_tests PRIVATE ${HISTVS_WARNINGS})
gtest_discover_tests(histvs_kernel_tests DISCOVERY_TIMEOUT 60)
