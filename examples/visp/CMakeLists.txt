# ViSP's photometric visual servoing example, three ways: with ViSP's own
# photometric feature and law (the reference), with histvs's whole method
# swapped in through the histvs::visp helper, and with histvs's histogram
# feature in a vpServo. Built against an installed histvs:
#   cmake -S examples/visp -B build/examples-visp -DCMAKE_PREFIX_PATH=<histvs prefix>
# scripts/test builds and runs them; docs/visp.md explains them.
cmake_minimum_required(VERSION 3.22)
project(histvs_visp_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(histvs CONFIG REQUIRED COMPONENTS visp)
find_package(VISP REQUIRED COMPONENTS visp_core visp_visual_features visp_vs visp_robot visp_io)
foreach(example IN ITEMS photometric histvs_servo histvs_vpservo)
  add_executable(${example} ${example}.cpp example_scene.cpp)
  target_link_libraries(${example} PRIVATE histvs::visp visp_vs visp_robot visp_io)
  target_compile_options(${example} PRIVATE -Wall -Wextra -Wpedantic -Werror)
endforeach()
