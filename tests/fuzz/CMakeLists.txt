# libFuzzer targets (docs/reliability.md): the scene loader, the image loader
# and the command line, each under AddressSanitizer and UBSan. Built when
# HISTVS_BUILD_FUZZ is ON; scripts/fuzz configures, builds and runs them.
#
# For coverage-guided fuzzing the library code itself must carry libFuzzer's
# instrumentation, so configure the whole tree with it, as the `fuzz` preset
# and scripts/fuzz do:
#   -DCMAKE_CXX_COMPILER=clang++
#   -DCMAKE_CXX_FLAGS="-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer"
#   -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined"
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR
    "HISTVS_BUILD_FUZZ=ON needs Clang (libFuzzer is part of Clang), but the C++ compiler is "
    "${CMAKE_CXX_COMPILER_ID} (${CMAKE_CXX_COMPILER}). Configure a fresh build directory with "
    "-DCMAKE_CXX_COMPILER=clang++ (cmake --preset fuzz, or scripts/fuzz), or set HISTVS_BUILD_FUZZ=OFF.")
endif()
if(NOT HISTVS_BUILD_SIM)
  message(FATAL_ERROR "HISTVS_BUILD_FUZZ=ON needs HISTVS_BUILD_SIM=ON: the fuzz targets drive the simulator's "
                      "scene loader, texture loader and command line.")
endif()
if(NOT CMAKE_CXX_FLAGS MATCHES "fuzzer-no-link")
  message(WARNING
    "HISTVS_BUILD_FUZZ=ON but CMAKE_CXX_FLAGS lacks -fsanitize=fuzzer-no-link,address,undefined: only the fuzz "
    "harnesses are instrumented, so libFuzzer sees no coverage inside the library. Use cmake --preset fuzz or "
    "scripts/fuzz.")
endif()

set(HISTVS_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)

add_library(histvs_fuzz_support OBJECT fuzz_support.cpp)
target_link_libraries(histvs_fuzz_support PRIVATE histvs_lib)
target_compile_options(histvs_fuzz_support PRIVATE ${HISTVS_FUZZ_FLAGS} ${HISTVS_WARNINGS})

function(histvs_add_fuzzer name)
  add_executable(${name} ${name}.cpp $<TARGET_OBJECTS:histvs_fuzz_support>)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_compile_options(${name} PRIVATE ${HISTVS_FUZZ_FLAGS} ${HISTVS_WARNINGS})
  target_link_options(${name} PRIVATE ${HISTVS_FUZZ_FLAGS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
endfunction()

histvs_add_fuzzer(fuzz_scene_loader histvs_sim)
histvs_add_fuzzer(fuzz_image_loader histvs_sim)
histvs_add_fuzzer(fuzz_cli histvs_cli_commands)

add_custom_target(histvs_fuzzers DEPENDS fuzz_scene_loader fuzz_image_loader fuzz_cli)
