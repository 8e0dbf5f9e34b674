# histvs::visp: the optional ViSP component (built when ViSP is found). A
# vpBasicFeature for vpServo loops, the whole servo behind ViSP's types, and
# conversions of ViSP's images, poses and camera parameters. C++17, as
# ViSP 3.5's headers require.
#
# find_package(VISP) sets CMAKE_CXX_STANDARD to 17 in the scope it is called
# from, so it is called here, in this directory's scope, not at the top.
find_package(VISP QUIET COMPONENTS visp_core visp_visual_features)
if(NOT VISP_FOUND)
  message(STATUS "histvs::visp: ViSP not found (libvisp-dev), the component is not built")
  return()
endif()
message(STATUS "histvs::visp: ViSP ${VISP_VERSION} found, building the component")
add_library(histvs_visp
  src/conversions.cpp
  src/feature_histogram_grid.cpp
  src/servo.cpp)
add_library(histvs::visp ALIAS histvs_visp)
set_target_properties(histvs_visp PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF
                                             EXPORT_NAME visp OUTPUT_NAME histvs_visp)
target_include_directories(histvs_visp PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# ViSP's imported targets do not carry its own include folder; the installed
# package adds VISP_INCLUDE_DIRS the same way (cmake/histvsConfig.cmake.in).
target_include_directories(histvs_visp SYSTEM PUBLIC "$<BUILD_INTERFACE:${VISP_INCLUDE_DIRS}>")
target_link_libraries(histvs_visp PUBLIC histvs_lib visp_core visp_visual_features)
target_compile_options(histvs_visp PRIVATE ${HISTVS_WARNINGS})
