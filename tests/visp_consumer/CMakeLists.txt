# A ViSP program that links the installed histvs package: C++17 (ViSP 3.5's
# headers are not valid C++20), ViSP and histvs headers in the same file, no
# workaround. Built and run by scripts/test with
# -DCMAKE_PREFIX_PATH=<install prefix>. Not part of the main build.
cmake_minimum_required(VERSION 3.22)
project(histvs_visp_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(VISP REQUIRED COMPONENTS visp_core visp_robot visp_io)
find_package(histvs CONFIG REQUIRED)
add_executable(visp_servo main.cpp)
target_include_directories(visp_servo SYSTEM PRIVATE ${VISP_INCLUDE_DIRS})
target_link_libraries(visp_servo PRIVATE histvs::histvs ${VISP_LIBRARIES})
target_compile_options(visp_servo PRIVATE -Wall -Wextra -Wpedantic -Werror)
