# histvs::io: the optional file component of the library (built when
# OpenCV's imgcodecs is found). Depth maps from RGB-D sensors and other
# programs: 16-bit PNG and TIFF in sensor units, raw float32 in metres,
# validated as the servo needs them (histvs/io/depth_map_file.hpp). The
# library itself reads no file; a robot program that has its depth maps as
# files links this, the simulator does too.
find_package(OpenCV QUIET COMPONENTS core imgcodecs)
if(NOT OpenCV_FOUND)
  message(STATUS "histvs::io: OpenCV (core, imgcodecs) not found (libopencv-dev), the component is not built")
  return()
endif()
add_library(histvs_io src/depth_map_file.cpp)
add_library(histvs::io ALIAS histvs_io)
set_target_properties(histvs_io PROPERTIES EXPORT_NAME io OUTPUT_NAME histvs_io)
target_include_directories(histvs_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(histvs_io SYSTEM PUBLIC "$<BUILD_INTERFACE:${OpenCV_INCLUDE_DIRS}>")
target_link_libraries(histvs_io PUBLIC histvs_lib opencv_core PRIVATE opencv_imgcodecs)
target_compile_options(histvs_io PRIVATE ${HISTVS_WARNINGS})
