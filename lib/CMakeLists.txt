# The public library: features, interaction matrices, control laws, servo loop.
add_library(histvs_lib
  src/camera.cpp
  src/pose.cpp
  src/prepared_depth.cpp
  src/depth_mode.cpp
  src/window_layout.cpp
  src/histogram_grid.cpp
  src/matusita.cpp
  src/robust_windows.cpp
  src/photometric.cpp
  src/control_law.cpp
  src/velocity_limits.cpp
  src/workspace.cpp
  src/robot_model.cpp
  src/histogram_servo_feature.cpp
  src/photometric_servo_feature.cpp
  src/mutual_information.cpp
  src/mutual_information_servo_feature.cpp
  src/light_tracker.cpp
  src/preprocessed_servo_feature.cpp
  src/zncc_servo_feature.cpp
  src/orientation_servo_feature.cpp
  src/colour_servo_feature.cpp
  src/combined_servo_feature.cpp
  src/names.cpp
  src/parallel.cpp
  src/method.cpp
  src/texture_coverage.cpp
  src/roll_search.cpp
  src/servo.cpp
  src/servo_loop.cpp
  src/replay.cpp
  src/replay_report.cpp
  src/depth_registration.cpp
  src/method_json.cpp
  src/method_option.cpp
  src/option_fields.cpp
  src/report.cpp)
add_library(histvs::histvs ALIAS histvs_lib)
# include/: the public headers, installed. internal/: the feature classes,
# the depth selector, the thread pool and the workspace hold, which a
# program reaches through method.hpp's Stage and makeFeature and through
# StopRules; the simulator, the bindings, the
# benchmarks and the tests of this tree include them, an installed package
# does not have them.
target_include_directories(histvs_lib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/internal>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(histvs_lib PUBLIC histvs_kernels Eigen3::Eigen nlohmann_json::nlohmann_json PRIVATE TBB::tbb)
target_compile_options(histvs_lib PRIVATE ${HISTVS_WARNINGS})
set_target_properties(histvs_lib PROPERTIES OUTPUT_NAME histvs EXPORT_NAME histvs)
# The library builds as C++20 (CMAKE_CXX_STANDARD); its public headers are
# C++17 and so is what it asks of a consumer, so that C++17 code bases (ViSP
# 3.5's headers are not valid C++20) can include it. tests/CMakeLists.txt
# compiles every public header on its own as C++17.
target_compile_features(histvs_lib PUBLIC cxx_std_17)
