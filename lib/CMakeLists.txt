# The public library: features, interaction matrices, control laws, servo loop.
add_library(histvs_lib
  src/camera.cpp
  src/pose.cpp
  src/depth_mode.cpp
  src/window_layout.cpp
  src/histogram_grid.cpp
  src/matusita.cpp
  src/photometric.cpp
  src/control_law.cpp
  src/histogram_servo_feature.cpp
  src/photometric_servo_feature.cpp
  src/staged_servo_feature.cpp
  src/preprocessed_servo_feature.cpp
  src/servo_loop.cpp)
add_library(histvs::histvs ALIAS histvs_lib)
target_include_directories(histvs_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(histvs_lib PUBLIC histvs_kernels Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE TBB::tbb)
target_compile_options(histvs_lib PRIVATE ${HISTVS_WARNINGS})
set_target_properties(histvs_lib PROPERTIES OUTPUT_NAME histvs EXPORT_NAME histvs)
target_compile_features(histvs_lib PUBLIC cxx_std_20)
