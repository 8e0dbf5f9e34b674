# The histvs program's tests: each runs the program (HISTVS_CLI) as a user
# would, for its reports, exit codes, studies, shards, crashes and Slurm
# submissions.
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(histvs_cli_tests
  cli_test.cpp
  hostile_input_test.cpp
  study_test.cpp
  study_scene_test.cpp
  study_crash_test.cpp
  depth_study_test.cpp
  submit_test.cpp
  conditions_cli_test.cpp
  look_at_cli_test.cpp
  method_file_cli_test.cpp
  replay_cli_test.cpp)
# histvs_cli_commands for submit_test, which feeds the Slurm output parsers directly.
target_link_libraries(histvs_cli_tests PRIVATE histvs_sim histvs_cli_commands GTest::gtest_main)
# tests/ for shell_support.hpp, tests/sim for visp_images.hpp.
target_include_directories(histvs_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/tests/sim)
target_compile_options(histvs_cli_tests PRIVATE ${HISTVS_WARNINGS})
target_compile_definitions(histvs_cli_tests PRIVATE HISTVS_CLI="$<TARGET_FILE:histvs_cli>"
                                                   HISTVS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(histvs_cli_tests histvs_cli)
gtest_discover_tests(histvs_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# SIGKILLs at random moments and two writers on one folder, a few of each
# (the script's defaults, 100 and 100, are the measurement of
# docs/reliability.md). Not under the sanitizers, where its study takes
# twenty times as long; their suite runs the study folders' C++ tests.
if(NOT CMAKE_CXX_FLAGS MATCHES "sanitize")
  add_test(NAME StudyCrash.RandomKillsAndTwoWriters COMMAND ${PROJECT_SOURCE_DIR}/scripts/test-study-crashes 10 10)
  set_tests_properties(StudyCrash.RandomKillsAndTwoWriters PROPERTIES
    ENVIRONMENT "HISTVS_CLI=$<TARGET_FILE:histvs_cli>" TIMEOUT 600)
endif()
