# The Debian packages (README, docs/usage.md "Installing the Debian
# packages"): `cpack -G DEB` in a build folder writes
#   histvs_<version>_amd64.deb      the histvs program and its man page, the
#                                   Python package under Debian's
#                                   dist-packages, the plotting scripts
#   histvs-dev_<version>_amd64.deb  the static libraries (histvs, its kernels
#                                   and histvs::visp), the headers, the CMake
#                                   package and histvs.pc; it depends on
#                                   histvs, so that `apt remove histvs`
#                                   removes both
# The split keeps the development packages a C++ consumer needs (Eigen, TBB,
# Highway, nlohmann-json) off machines that only run the program or the
# Python package. The runtime's shared-library dependencies are read from
# its binaries (dpkg-shlibdeps). Included at the end of the top-level
# CMakeLists.txt, after cmake/install.cmake.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME histvs)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "${PROJECT_DESCRIPTION}")
set(HISTVS_PACKAGE_MAINTAINER "histvs developers <histvs@example.org>"
    CACHE STRING "The Maintainer field of the Debian packages")
set(CPACK_PACKAGE_CONTACT "${HISTVS_PACKAGE_MAINTAINER}")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_GROUPING ONE_PER_GROUP)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)

set(CPACK_DEBIAN_HISTVS_PACKAGE_NAME histvs)
# The long descriptions, below the summary (CPACK_PACKAGE_DESCRIPTION_SUMMARY).
set(CPACK_DEBIAN_HISTVS_DESCRIPTION "The histvs program (servo runs in the simulator, Monte-Carlo studies on one
machine or a Slurm cluster, replays of recorded sequences through the servo)
with its man page and plotting scripts, and the histvs Python package
(Bateux & Marchand, ICRA 2015).")
set(CPACK_DEBIAN_HISTVS_PACKAGE_SHLIBDEPS ON)
# The Python module is built for one interpreter version (its file name says
# which), as Debian's own Python packages are.
if(Python_VERSION_MAJOR AND Python_VERSION_MINOR)
  math(EXPR _histvs_python_next "${Python_VERSION_MINOR} + 1")
  set(_histvs_python_depends
      "python3 (>= ${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}), python3 (<< ${Python_VERSION_MAJOR}.${_histvs_python_next}), python3-numpy")
else()
  set(_histvs_python_depends "python3, python3-numpy")
endif()
set(CPACK_DEBIAN_HISTVS_PACKAGE_DEPENDS "${_histvs_python_depends}")
set(CPACK_DEBIAN_HISTVS_PACKAGE_RECOMMENDS "python3-matplotlib, visp-images-data")
# Python's bytecode for the package is compiled after installation and
# removed before removal, as Debian's Python packages do, so that removing
# the package leaves no __pycache__ behind.
set(CPACK_DEBIAN_HISTVS_PACKAGE_CONTROL_EXTRA
    "${CMAKE_CURRENT_LIST_DIR}/debian/postinst;${CMAKE_CURRENT_LIST_DIR}/debian/prerm")

set(CPACK_DEBIAN_DEV_PACKAGE_NAME histvs-dev)
set(CPACK_DEBIAN_DEV_DESCRIPTION "The development files: the static libraries (histvs::histvs, histvs::io for
depth-map files and, built with ViSP, histvs::visp), their C++17 headers, the
CMake package (find_package(histvs CONFIG)) and the pkg-config file histvs.pc.")
set(CPACK_DEBIAN_DEV_PACKAGE_DEPENDS
    "histvs (= ${PROJECT_VERSION}), libeigen3-dev, libtbb-dev, libhwy-dev, nlohmann-json3-dev")
set(CPACK_DEBIAN_DEV_PACKAGE_SUGGESTS "libvisp-dev, libopencv-dev, pkg-config, cmake")

# The variables above are read when CPack is included; the components are
# declared after it.
include(CPack)

cpack_add_component_group(histvs)
cpack_add_component_group(dev)
cpack_add_component(Runtime GROUP histvs)
cpack_add_component(Python GROUP histvs)
cpack_add_component(Development GROUP dev)
