# Installation: the static libraries and their headers, the histvs program
# with its man page and plotting scripts, the Python package, an exported
# CMake package (find_package(histvs CONFIG)) and a pkg-config file
# (histvs.pc); cmake/package.cmake makes the Debian packages of them. Included at the end of the top-level
# CMakeLists.txt, after all targets are defined.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(HISTVS_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/histvs"
    CACHE STRING "Where histvsConfig.cmake is installed (relative to the prefix)")

# --- libraries and headers --------------------------------------------------
set(_histvs_export_targets "")
foreach(_t IN ITEMS histvs_kernels histvs_lib)
  if(TARGET ${_t})
    list(APPEND _histvs_export_targets ${_t})
  else()
    message(WARNING "histvs install: target ${_t} is not defined; it will not be installed")
  endif()
endforeach()

if(_histvs_export_targets)
  install(TARGETS ${_histvs_export_targets}
          EXPORT histvsTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT Development
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT Runtime
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT Runtime)
endif()

# Of the kernels' headers, those the library's public headers include: the
# types, and the passes whose results HistogramGrid, Photometric and
# MutualInformation hold. The others (SIMD plumbing, gradients, blur, depth
# edges, the orientation, ZNCC and colour passes) are the library's own
# business. scripts/test checks that the installed headers compile on their
# own and that there are at most 30 of them.
if(TARGET histvs_kernels)
  install(FILES
            ${PROJECT_SOURCE_DIR}/kernels/include/histvs_kernels/types.hpp
            ${PROJECT_SOURCE_DIR}/kernels/include/histvs_kernels/histogram_pass.hpp
            ${PROJECT_SOURCE_DIR}/kernels/include/histvs_kernels/photometric_pass.hpp
            ${PROJECT_SOURCE_DIR}/kernels/include/histvs_kernels/joint_histogram.hpp
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/histvs_kernels COMPONENT Development)
endif()
if(TARGET histvs_lib)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/lib/include/histvs
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT Development
          FILES_MATCHING PATTERN "*.hpp")
endif()

# --- the optional components, each on its own export set so that the
# package works without it and find_package(histvs COMPONENTS <name>) asks
# for it: visp (histvs::visp, with ViSP) and io (histvs::io, with OpenCV).
# lib/<name>/include/histvs/<name> holds a component's headers; its targets
# file is histvs<Name>Targets.cmake, which histvsConfig.cmake includes. ---
function(histvs_install_component target name export)
  if(NOT TARGET ${target})
    return()
  endif()
  install(TARGETS ${target}
          EXPORT ${export}
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT Development
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT Runtime)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/lib/${name}/include/histvs/${name}
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/histvs COMPONENT Development
          FILES_MATCHING PATTERN "*.hpp")
  install(EXPORT ${export}
          FILE ${export}.cmake
          NAMESPACE histvs::
          DESTINATION ${HISTVS_INSTALL_CMAKEDIR}
          COMPONENT Development)
endfunction()
histvs_install_component(histvs_visp visp histvsVispTargets)
histvs_install_component(histvs_io io histvsIoTargets)

# --- the command-line program, its man page and its plotting scripts --------
# The study and replay commands find the scripts in share/histvs/scripts
# beside bin/ (sim/cli/plot_script.hpp).
if(TARGET histvs_cli)
  install(TARGETS histvs_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT Runtime)
  install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/plot_study.py ${PROJECT_SOURCE_DIR}/scripts/plot_replay.py
                   ${PROJECT_SOURCE_DIR}/scripts/plot_run.py ${PROJECT_SOURCE_DIR}/scripts/plot_depth_edges.py
                   ${PROJECT_SOURCE_DIR}/scripts/plot_fidelity.py
          DESTINATION ${CMAKE_INSTALL_DATADIR}/histvs/scripts COMPONENT Runtime)
endif()
if(TARGET histvs_man)
  install(FILES ${CMAKE_BINARY_DIR}/man/histvs.1.gz DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 COMPONENT Runtime)
endif()

# --- the Python package (lib/python; sim/python adds to it) ------------------
# Debian's python3 reads <prefix>/lib/python3/dist-packages for prefix /usr;
# for any other prefix, put that folder on PYTHONPATH (docs/python.md).
set(HISTVS_PYTHON_INSTALL_DIR "lib/python3/dist-packages"
    CACHE STRING "Where the histvs Python package is installed (relative to the prefix)")
if(TARGET _histvs)
  install(TARGETS _histvs LIBRARY DESTINATION ${HISTVS_PYTHON_INSTALL_DIR}/histvs COMPONENT Python)
  install(FILES ${PROJECT_SOURCE_DIR}/lib/python/histvs/__init__.py
                ${CMAKE_BINARY_DIR}/python/histvs/__init__.pyi
                ${PROJECT_SOURCE_DIR}/lib/python/histvs/py.typed
          DESTINATION ${HISTVS_PYTHON_INSTALL_DIR}/histvs COMPONENT Python)
endif()

# --- CMake package: histvsTargets.cmake, histvsConfig.cmake, version --------
if(_histvs_export_targets)
  install(EXPORT histvsTargets
          FILE histvsTargets.cmake
          NAMESPACE histvs::
          DESTINATION ${HISTVS_INSTALL_CMAKEDIR}
          COMPONENT Development)
endif()

# Dependencies consumers need: always Eigen (public), TBB and Highway (private,
# but the libraries are static so they are needed at link time), plus any other
# package the two libraries link (detected from their link lists, so adding a
# dependency in lib/ or kernels/ does not silently break the package).
set(HISTVS_FIND_DEPENDENCIES "find_dependency(Eigen3 3.3 NO_MODULE)
find_dependency(TBB)
find_dependency(hwy)")
set(HISTVS_PC_REQUIRES "eigen3")
set(_histvs_links "")
foreach(_t IN LISTS _histvs_export_targets)
  foreach(_p IN ITEMS LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
    get_target_property(_l ${_t} ${_p})
    if(_l)
      list(APPEND _histvs_links ${_l})
    endif()
  endforeach()
endforeach()
# package name | target prefix | find_dependency arguments | pkg-config module
set(_histvs_optional_deps
  "nlohmann_json|nlohmann_json::|nlohmann_json 3|nlohmann_json"
  "yaml-cpp|yaml-cpp|yaml-cpp|yaml-cpp"
  "OpenCV|opencv_|OpenCV|opencv4")
foreach(_d IN LISTS _histvs_optional_deps)
  string(REPLACE "|" ";" _d "${_d}")
  list(GET _d 1 _prefix)
  list(GET _d 2 _args)
  list(GET _d 3 _pc)
  foreach(_l IN LISTS _histvs_links)
    string(FIND "${_l}" "${_prefix}" _pos)
    if(_pos GREATER_EQUAL 0)
      string(APPEND HISTVS_FIND_DEPENDENCIES "\nfind_dependency(${_args})")
      string(APPEND HISTVS_PC_REQUIRES " ${_pc}")
      break()
    endif()
  endforeach()
endforeach()

configure_package_config_file(
  ${CMAKE_CURRENT_LIST_DIR}/histvsConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/histvsConfig.cmake
  INSTALL_DESTINATION ${HISTVS_INSTALL_CMAKEDIR})
# Pre-1.0: a minor version bump may break the API.
write_basic_package_version_file(
  ${CMAKE_CURRENT_BINARY_DIR}/histvsConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/histvsConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/histvsConfigVersion.cmake
        DESTINATION ${HISTVS_INSTALL_CMAKEDIR}
        COMPONENT Development)

# --- pkg-config: histvs.pc ----------------------------------------------------
# The prefix is computed from the .pc file's own location (${pcfiledir}) so the
# file stays correct for `cmake --install --prefix <dir>` and DESTDIR installs.
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(HISTVS_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
  set(HISTVS_PC_LIBDIR "${CMAKE_INSTALL_LIBDIR}")
else()
  file(RELATIVE_PATH _histvs_pc_up "/_p/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/_p")
  string(REGEX REPLACE "/$" "" _histvs_pc_up "${_histvs_pc_up}")
  set(HISTVS_PC_PREFIX "\${pcfiledir}/${_histvs_pc_up}")
  set(HISTVS_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
endif()
if(IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(HISTVS_PC_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}")
else()
  set(HISTVS_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
endif()
configure_file(${CMAKE_CURRENT_LIST_DIR}/histvs.pc.in ${CMAKE_CURRENT_BINARY_DIR}/histvs.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/histvs.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
        COMPONENT Development)
