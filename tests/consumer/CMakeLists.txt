# A downstream project using the installed histvs package; built by scripts/test
# with -DCMAKE_PREFIX_PATH=<install prefix>. Not part of the main build. It is
# C++17 on purpose: the package asks no more of its consumers.
cmake_minimum_required(VERSION 3.22)
project(histvs_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(histvs CONFIG REQUIRED COMPONENTS io)
add_executable(app main.cpp)
target_link_libraries(app PRIVATE histvs::histvs)
# The file component: depth maps from files (docs/usage.md).
add_executable(io_app io_main.cpp)
target_link_libraries(io_app PRIVATE histvs::io)
