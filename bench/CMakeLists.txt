find_package(benchmark REQUIRED)
find_package(VISP QUIET)
# VISPConfig.cmake sets CMAKE_CXX_STANDARD to 17 in this scope; histvs is C++20.
set(CMAKE_CXX_STANDARD 20)

add_executable(histvs_bench
  histvs_bench.cpp
  bench_images.cpp
  servo_frames.cpp
  peer_opencv_bench.cpp
  kernels_bench.cpp
  raycast_bench.cpp
  servo_bench.cpp
  mi_bench.cpp
  colour_bench.cpp)
target_link_libraries(histvs_bench PRIVATE histvs_sim benchmark::benchmark ${OpenCV_LIBS})
target_compile_options(histvs_bench PRIVATE ${HISTVS_WARNINGS})
if(VISP_FOUND)
  message(STATUS "histvs_bench: ViSP ${VISP_VERSION} found, peer/visp_* benchmarks enabled")
  # ViSP parallelises with OpenMP; the peers set its thread count.
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  # ViSP 3.5's headers are not valid C++20 (template-id constructors), so
  # its peers compile as C++17 on their own; they see only plain histvs headers.
  add_library(histvs_visp_peers OBJECT peer_visp_bench.cpp)
  set_target_properties(histvs_visp_peers PROPERTIES CXX_STANDARD 17)
  target_include_directories(histvs_visp_peers SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
  # Headers only, not histvs_sim itself: its usage requirements demand C++20.
  target_include_directories(histvs_visp_peers PRIVATE
    $<TARGET_PROPERTY:histvs_sim,INTERFACE_INCLUDE_DIRECTORIES>)
  target_link_libraries(histvs_visp_peers PRIVATE benchmark::benchmark ${VISP_LIBRARIES} OpenMP::OpenMP_CXX)
  target_sources(histvs_bench PRIVATE $<TARGET_OBJECTS:histvs_visp_peers>)
  target_link_libraries(histvs_bench PRIVATE ${VISP_LIBRARIES} OpenMP::OpenMP_CXX)
else()
  message(STATUS "histvs_bench: ViSP not found (libvisp-dev), peer/visp_* benchmarks disabled")
endif()
set_target_properties(histvs_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
