# The simulator's tests: renderers, conditions, plant and robot, scenarios
# and closed loops, studies' folders, recorded sequences. They link the
# simulator and not the histvs program (its tests are in tests/cli).
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(histvs_sim_tests
  fidelity_test.cpp
  planar_renderer_test.cpp
  lighting_test.cpp
  closed_loop_test.cpp
  bad_input_test.cpp
  depth_mode_test.cpp
  occlusion_test.cpp
  robustness_test.cpp
  look_at_draws_test.cpp
  study_folder_test.cpp
  servo_test.cpp
  orientation_test.cpp
  colour_test.cpp
  combined_test.cpp
  mi_servo_test.cpp
  robot_test.cpp
  recorded_sequence_test.cpp
  method_file_test.cpp
  conditions_test.cpp
  roll_search_servo_test.cpp)
target_link_libraries(histvs_sim_tests PRIVATE histvs_sim GTest::gtest_main)
# tests/: the library suites' views (lib/planar_view.hpp) and shell_support.hpp.
target_include_directories(histvs_sim_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_options(histvs_sim_tests PRIVATE ${HISTVS_WARNINGS})
gtest_discover_tests(histvs_sim_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
