# The simulator: scenes, renderers, the free-flying camera, and the histvs
# program. It links the library; the library never sees it.
#
# The Embree ray caster renders scenes of planes, boxes, spheres, reliefs and
# OBJ meshes described in YAML, with exact per-pixel depth and object ids.
# Embree, yaml-cpp and tinyobjloader stay private: the public headers only
# use Eigen, OpenCV and histvs types.
find_package(embree 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(tinyobjloader REQUIRED)

add_library(histvs_sim
  src/render/texture.cpp
  src/render/planar_renderer.cpp
  src/render/shading.cpp
  src/render/planar_shading.cpp
  src/plant/simulated_plant.cpp
  src/plant/simulated_robot.cpp
  src/plant/calibration_error.cpp
  src/plant/robot_setup.cpp
  src/plant/conditions.cpp
  src/plant/perturbation.cpp
  src/scenarios/scenario.cpp
  src/scenarios/scenario_run.cpp
  src/scenarios/fidelity.cpp
  src/scenarios/occlusion_fidelity.cpp
  src/scenarios/scene_overrides.cpp
  src/studies/study_runner.cpp
  src/studies/study_folder.cpp
  src/studies/run_log.cpp
  src/studies/output_folder.cpp
  src/studies/compare_study.cpp
  src/studies/draws.cpp
  src/studies/servo_run_row.cpp
  src/studies/depth_study.cpp
  src/files/atomic_file.cpp
  src/files/method_files.cpp
  src/files/visp_depth_file.cpp
  src/files/pose_file.cpp
  src/files/recorded_sequence.cpp
  src/raycast/embree_handles.cpp
  src/raycast/scene_description.cpp
  src/raycast/scene_loader.cpp
  src/raycast/scene_presets.cpp
  src/raycast/occlusion_scenes.cpp
  src/raycast/obj_mesh.cpp
  src/raycast/exact_hit.cpp
  src/raycast/texture_mapping.cpp
  src/raycast/raycast_scene.cpp
  src/raycast/raycast_renderer.cpp)
target_include_directories(histvs_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(histvs_sim PUBLIC histvs_lib histvs_io ${OpenCV_LIBS}
  PRIVATE TBB::tbb embree yaml-cpp tinyobjloader::tinyobjloader)
target_include_directories(histvs_sim SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_compile_options(histvs_sim PRIVATE ${HISTVS_WARNINGS})
# sqrt without the errno branch: the planar renderer's shading loop vectorises.
set_source_files_properties(src/render/planar_shading.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)

# The commands as a library, so that tests and fuzz targets drive the same
# parsing and validation the program runs; main.cpp only dispatches.
add_library(histvs_cli_commands STATIC
  cli/commands.cpp
  cli/parse.cpp
  cli/robot_options.cpp
  cli/servo_command.cpp
  cli/study_command.cpp
  cluster/submit_command.cpp
  cli/fidelity_command.cpp
  cli/occlusion_fidelity_command.cpp
  cli/render_command.cpp
  cli/replay_command.cpp
  cli/plot_script.cpp
  cli/difference_image.cpp)
target_link_libraries(histvs_cli_commands PUBLIC histvs_sim CLI11::CLI11 nlohmann_json::nlohmann_json)
target_include_directories(histvs_cli_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli ${CMAKE_CURRENT_SOURCE_DIR}/cluster)
target_compile_options(histvs_cli_commands PRIVATE ${HISTVS_WARNINGS})

add_executable(histvs_cli cli/main.cpp)
target_link_libraries(histvs_cli PRIVATE histvs_cli_commands)
target_compile_options(histvs_cli PRIVATE ${HISTVS_WARNINGS})
set_target_properties(histvs_cli PROPERTIES OUTPUT_NAME histvs RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_compile_definitions(histvs_cli_commands PRIVATE HISTVS_VERSION="${PROJECT_VERSION}")
# The man page, written from the program's help by scripts/make_man_page.py
# so that it says what `histvs COMMAND --help` says; cmake/install.cmake
# installs it (and the Debian package ships it).
find_program(HISTVS_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(HISTVS_PYTHON3 python3)
if(HISTVS_PYTHON3)
  set(HISTVS_MAN_PAGE ${CMAKE_BINARY_DIR}/man/histvs.1.gz)
  add_custom_command(OUTPUT ${HISTVS_MAN_PAGE}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_BINARY_DIR}/man
    COMMAND ${HISTVS_PYTHON3} ${PROJECT_SOURCE_DIR}/scripts/make_man_page.py $<TARGET_FILE:histvs_cli>
            ${PROJECT_VERSION} ${HISTVS_MAN_PAGE}
    DEPENDS histvs_cli ${PROJECT_SOURCE_DIR}/scripts/make_man_page.py
    COMMENT "Writing the histvs(1) man page from the program's help"
    VERBATIM)
  add_custom_target(histvs_man ALL DEPENDS ${HISTVS_MAN_PAGE})
else()
  message(STATUS "histvs: no python3, so no man page")
endif()
# The study and replay commands draw their figures with the plotting scripts
# installed beside the program, or else those of this tree (HISTVS_SCRIPTS in
# the environment points elsewhere; cli/plot_script.hpp).
target_compile_definitions(histvs_cli_commands PRIVATE HISTVS_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts"
  HISTVS_SCRIPTS_INSTALL_DIR="${CMAKE_INSTALL_DATADIR}/histvs/scripts")
set_target_properties(histvs_cli PROPERTIES OUTPUT_NAME histvs RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
