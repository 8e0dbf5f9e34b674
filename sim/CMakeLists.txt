# The simulator: scenes, renderers, the free-flying camera, and the histvs
# program. It links the library; the library never sees it.
add_library(histvs_sim
  src/texture.cpp
  src/planar_renderer.cpp
  src/simulated_plant.cpp
  src/scenario.cpp
  src/scenario_run.cpp
  src/fidelity.cpp
  src/study_runner.cpp
  src/compare_study.cpp
  src/atomic_file.cpp)
target_include_directories(histvs_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(histvs_sim PUBLIC histvs_lib ${OpenCV_LIBS} PRIVATE TBB::tbb)
target_include_directories(histvs_sim SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_options(histvs_sim PRIVATE ${HISTVS_WARNINGS})

add_executable(histvs_cli
  cli/main.cpp
  cli/parse.cpp
  cli/servo_command.cpp
  cli/study_command.cpp
  cli/fidelity_command.cpp
  cli/report.cpp)
target_link_libraries(histvs_cli PRIVATE histvs_sim CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_options(histvs_cli PRIVATE ${HISTVS_WARNINGS})
set_target_properties(histvs_cli PROPERTIES OUTPUT_NAME histvs RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
add_subdirectory(raycast)
