# The library's tests: they link the library and GoogleTest only (no
# simulator, OpenCV, Embree or CLI11), so they build and run wherever the
# library does. Their views come from planar_view.hpp.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(histvs_lib_tests
  pose_test.cpp
  control_test.cpp
  parallel_test.cpp
  light_tracker_test.cpp
  robust_scale_test.cpp
  derivative_exactness_test.cpp
  histogram_grid_test.cpp
  kernel_form_test.cpp
  mi_fidelity_test.cpp
  mutual_information_test.cpp
  photometric_test.cpp
  replay_test.cpp
  simd_parity_test.cpp
  zncc_test.cpp
  method_option_test.cpp
  method_edit_test.cpp
  option_schema_test.cpp
  roll_search_test.cpp
  workspace_test.cpp)
target_link_libraries(histvs_lib_tests PRIVATE histvs::histvs GTest::gtest_main)
# robust_scale_test, light_tracker_test and roll_search_test read the library's private headers.
target_include_directories(histvs_lib_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
target_compile_options(histvs_lib_tests PRIVATE ${HISTVS_WARNINGS})
gtest_discover_tests(histvs_lib_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Its own executable: it replaces the global operator new to count allocations.
add_executable(histvs_alloc_tests alloc_test.cpp)
target_link_libraries(histvs_alloc_tests PRIVATE histvs::histvs GTest::gtest_main)
target_compile_options(histvs_alloc_tests PRIVATE ${HISTVS_WARNINGS})
gtest_discover_tests(histvs_alloc_tests DISCOVERY_TIMEOUT 60)

# Every public header compiles on its own as C++17 (what the exported targets
# ask of a consumer), with the project's warnings as errors: one translation
# unit per header, built by a test so that a C++20-only construct in a header
# fails the suite.
file(GLOB _histvs_public_headers CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/lib/include/histvs/*.hpp
  ${PROJECT_SOURCE_DIR}/kernels/include/histvs_kernels/*.hpp)
set(_histvs_header_units "")
if(NOT OpenCV_FOUND)
  list(FILTER _histvs_public_headers EXCLUDE REGEX "opencv_interop\\.hpp$")
endif()
foreach(_h IN LISTS _histvs_public_headers)
  get_filename_component(_dir ${_h} DIRECTORY)
  get_filename_component(_dir ${_dir} NAME)
  get_filename_component(_name ${_h} NAME)
  string(MAKE_C_IDENTIFIER "${_dir}_${_name}" _id)
  set(_unit ${CMAKE_CURRENT_BINARY_DIR}/cxx17_headers/${_id}.cpp)
  file(CONFIGURE OUTPUT ${_unit} CONTENT
       "#include <${_dir}/${_name}>\nstatic_assert(__cplusplus == 201703L, \"compiled as C++17\");\n")
  list(APPEND _histvs_header_units ${_unit})
endforeach()
add_library(histvs_headers_cxx17 OBJECT EXCLUDE_FROM_ALL ${_histvs_header_units})
set_target_properties(histvs_headers_cxx17 PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON CXX_EXTENSIONS OFF)
target_link_libraries(histvs_headers_cxx17 PRIVATE histvs_lib)
# opencv_interop.hpp needs OpenCV's headers; without them (a library-only
# build) it is left out.
if(OpenCV_FOUND)
  target_include_directories(histvs_headers_cxx17 SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endif()
target_compile_options(histvs_headers_cxx17 PRIVATE -Wall -Wextra -Wpedantic -Werror)
add_test(NAME PublicHeaders.EachCompilesOnItsOwnAsCxx17
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target histvs_headers_cxx17)

# What `#include <histvs/servo.hpp>` brings: the servo, its method and the
# options of its stages, not the features' passes.
add_test(NAME PublicHeaders.ServoPullsInAtMost15
         COMMAND ${CMAKE_COMMAND} -DCXX=${CMAKE_CXX_COMPILER} -DHEADER=histvs/servo.hpp -DMAX=15
                 "-DINCLUDES=${PROJECT_SOURCE_DIR}/lib/include;${PROJECT_SOURCE_DIR}/kernels/include;${EIGEN3_INCLUDE_DIR}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/header_count.cmake
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
