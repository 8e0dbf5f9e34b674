# The hot loops: scalar reference passes. No dependency on lib/ or sim/.
add_library(histvs_kernels
  src/histogram_pass.cpp
  src/photometric_pass.cpp)
add_library(histvs::kernels ALIAS histvs_kernels)
target_include_directories(histvs_kernels PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_options(histvs_kernels PRIVATE ${HISTVS_WARNINGS})
set_target_properties(histvs_kernels PROPERTIES EXPORT_NAME kernels)
