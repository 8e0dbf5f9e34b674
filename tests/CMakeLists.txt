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
  lighting_test.cpp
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
  look_at_draws_test.cpp
  robust_scale_test.cpp
  light_tracker_test.cpp
  study_folder_test.cpp
  hostile_input_test.cpp
  study_crash_test.cpp
  kernel_form_test.cpp
  servo_test.cpp
  zncc_test.cpp
  orientation_test.cpp
  colour_test.cpp
  combined_test.cpp
  mutual_information_test.cpp
  mi_fidelity_test.cpp
  mi_servo_test.cpp
  submit_test.cpp
  parallel_test.cpp
  robot_test.cpp
  replay_test.cpp
  recorded_sequence_test.cpp
  study_scene_test.cpp
  method_file_test.cpp
  conditions_test.cpp)
# histvs_cli_commands for submit_test, which feeds the Slurm output parsers directly.
target_link_libraries(histvs_tests PRIVATE histvs_sim histvs_cli_commands GTest::gtest_main)
# robust_scale_test and light_tracker_test read the library's private headers.
target_include_directories(histvs_tests PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
target_compile_options(histvs_tests PRIVATE ${HISTVS_WARNINGS})
target_compile_definitions(histvs_tests PRIVATE HISTVS_CLI="$<TARGET_FILE:histvs_cli>"
                                               HISTVS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(histvs_tests histvs_cli)
gtest_discover_tests(histvs_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# SIGKILLs at random moments and two writers on one folder, a few of each
# (the script's defaults, 100 and 100, are the measurement of
# docs/reliability.md). Not under the sanitizers, where its study takes
# twenty times as long; their suite runs the study folders' C++ tests.
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME StudyCrash.RandomKillsAndTwoWriters COMMAND ${PROJECT_SOURCE_DIR}/scripts/test-study-crashes 10 10)
  set_tests_properties(StudyCrash.RandomKillsAndTwoWriters PROPERTIES
    ENVIRONMENT "HISTVS_CLI=$<TARGET_FILE:histvs_cli>" TIMEOUT 600)
endif()

# Its own executable: it replaces the global operator new to count allocations.
add_executable(histvs_alloc_tests alloc_test.cpp)
target_link_libraries(histvs_alloc_tests PRIVATE histvs_sim GTest::gtest_main)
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
target_include_directories(histvs_headers_cxx17 SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_options(histvs_headers_cxx17 PRIVATE -Wall -Wextra -Wpedantic -Werror)
add_test(NAME PublicHeaders.EachCompilesOnItsOwnAsCxx17
         COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target histvs_headers_cxx17)
