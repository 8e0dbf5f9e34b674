# The hot loops: scalar reference passes and their Highway-vectorised
# versions (compiled per instruction set, dispatched at run time). No
# dependency on lib/ or sim/.
find_package(hwy REQUIRED)

add_library(histvs_kernels
  src/histogram_pass.cpp
  src/photometric_pass.cpp
  src/histogram_pass_simd.cpp
  src/photometric_pass_simd.cpp
  src/gaussian_blur.cpp
  src/tile_range.cpp
  src/tile_range_simd.cpp
  src/zncc_pass.cpp
  src/zncc_pass_simd.cpp
  src/orientation_pass.cpp
  src/orientation_pass_simd.cpp
  src/depth_edges.cpp
  src/chromaticity.cpp
  src/chromaticity_simd.cpp
  src/texture_sampling.cpp
  src/texture_sampling_simd.cpp
  src/joint_histogram.cpp
  src/joint_histogram_simd.cpp)
add_library(histvs::kernels ALIAS histvs_kernels)
target_include_directories(histvs_kernels PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# foreach_target.h re-includes each *_simd.cpp by the name in
# HWY_TARGET_INCLUDE, so src/ must be on the include path.
target_include_directories(histvs_kernels PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(histvs_kernels PRIVATE hwy::hwy)
target_compile_options(histvs_kernels PRIVATE ${HISTVS_WARNINGS})
set_target_properties(histvs_kernels PROPERTIES EXPORT_NAME kernels)
target_compile_features(histvs_kernels PUBLIC cxx_std_17)  # as histvs_lib: C++17 public headers
