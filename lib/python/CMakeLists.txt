# The histvs Python module: _histvs (pybind11) inside the pure-Python package
# histvs, with its type stub. This folder binds the library and needs none
# of the simulator's dependencies; with the simulator built, sim/python adds
# its bindings to the same module (bindSimulator), else no_simulator.cpp
# stands in. The build tree's python/ folder is importable as it is
# (PYTHONPATH=build/release/python); cmake/install.cmake installs the
# package.
# NO_EXTRAS: no link-time optimisation, whose serial link step costs minutes
# for nothing measurable; the passes the bindings call are in the static
# libraries, optimised as they are built.
pybind11_add_module(_histvs MODULE NO_EXTRAS
  module.cpp
  images.cpp
  geometry.cpp
  features.cpp
  laws.cpp
  robot.cpp
  methods.cpp
  servo.cpp
  loop.cpp
  replay.cpp
  messages.cpp)
if(NOT HISTVS_BUILD_SIM)
  target_sources(_histvs PRIVATE no_simulator.cpp)
endif()
# fields.hpp binds the options from the library's schema, lib/src/option_fields.hpp.
target_include_directories(_histvs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/lib/src)
target_link_libraries(_histvs PRIVATE histvs_lib nlohmann_json::nlohmann_json)
target_compile_options(_histvs PRIVATE ${HISTVS_WARNINGS})
target_compile_definitions(_histvs PRIVATE HISTVS_VERSION="${PROJECT_VERSION}")
set(HISTVS_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/histvs)
set_target_properties(_histvs PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${HISTVS_PYTHON_PACKAGE_DIR})

# The pure-Python side of the package, copied beside the module at build time.
set(_histvs_python_files histvs/__init__.py histvs/py.typed)
foreach(_f IN LISTS _histvs_python_files)
  configure_file(${_f} ${CMAKE_BINARY_DIR}/python/${_f} COPYONLY)
endforeach()

# The type stub, written from its template with each options struct's fields
# from the library's schema (stub_fields.cpp).
add_executable(histvs_stub stub_fields.cpp)
target_include_directories(histvs_stub PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
target_link_libraries(histvs_stub PRIVATE histvs_lib nlohmann_json::nlohmann_json)
target_compile_options(histvs_stub PRIVATE ${HISTVS_WARNINGS})
set(HISTVS_PYTHON_STUB ${HISTVS_PYTHON_PACKAGE_DIR}/__init__.pyi)
add_custom_command(
  OUTPUT ${HISTVS_PYTHON_STUB}
  COMMAND histvs_stub ${CMAKE_CURRENT_SOURCE_DIR}/histvs/__init__.pyi.in ${HISTVS_PYTHON_STUB}
  DEPENDS histvs_stub ${CMAKE_CURRENT_SOURCE_DIR}/histvs/__init__.pyi.in
  COMMENT "Writing the Python stub from the options' schema"
  VERBATIM)
add_custom_target(histvs_python_stub ALL DEPENDS ${HISTVS_PYTHON_STUB})
add_dependencies(_histvs histvs_python_stub)
