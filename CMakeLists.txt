cmake_minimum_required(VERSION 3.25)
project(GeoTet VERSION 0.1.0 DESCRIPTION "Tetrahedral meshes of geological models" LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(GEOTET_BUILD_TESTS "Build the unit and end-to-end tests" ON)
option(GEOTET_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GEOTET_FUZZ "Build the libFuzzer harnesses of the readers (clang; implies GEOTET_SANITIZE)" OFF)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
include(GNUInstallDirs)

if(GEOTET_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GEOTET_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(GEOTET_SANITIZE ON)
  # Coverage instrumentation for everything; only the harnesses link libFuzzer's main.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(GEOTET_SANITIZE)
  # No recovery: any undefined behaviour fails the test that hit it. Invalid
  # enum loads alone are recoverable, so that tests/sanitizer/ubsan.supp can
  # suppress the one in CGAL's parallel mesher; halt_on_error=1 (the scripts'
  # UBSAN_OPTIONS) still stops on every other one.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fsanitize-recover=enum
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fsanitize-recover=enum)
endif()

# Every dependency comes from Debian 12's packages (scripts/install-deps.sh installs them).
find_package(CLI11 2.1 REQUIRED CONFIG)
find_package(CGAL 5.5 REQUIRED)
# The mesher drives CGAL 5.5's Mesh_3 below its documented interface (our
# protecting-ball layout, the optimisers' classes, constants copied from its
# headers: libcommon/src/mesher/mesh_cgal.cpp), so another CGAL is refused
# here rather than failing to compile or, worse, meshing differently.
if(CGAL_VERSION VERSION_LESS 5.5 OR CGAL_VERSION VERSION_GREATER_EQUAL 5.6)
  message(FATAL_ERROR "GeoTet supports CGAL 5.5.x (Debian 12 has 5.5.1); found CGAL ${CGAL_VERSION}. "
                      "docs/DEVELOPING.md says what a move to another CGAL takes.")
endif()
find_package(TBB REQUIRED CONFIG)
find_package(VTK 9.1 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOLegacy)

add_subdirectory(libcommon)
add_subdirectory(tools)
add_subdirectory(testdata/generator)

# Installed beside the tools: the page of our file format and the bundled
# examples with the picture script they use (share/geotet/examples runs as
# make -C /usr/share/geotet/examples BIN=/usr/bin OUT=/tmp/example).
install(FILES man/geotet-complex.5 DESTINATION ${CMAKE_INSTALL_MANDIR}/man5)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/geotet/examples)
install(PROGRAMS scripts/render_mesh.py DESTINATION ${CMAKE_INSTALL_DATADIR}/geotet/scripts)
# The license where Debian keeps a package's: /usr/share/doc/geotet/copyright.
install(FILES LICENSE DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/geotet RENAME copyright)
set(CPACK_RESOURCE_FILE_LICENSE ${PROJECT_SOURCE_DIR}/LICENSE)

# cpack -G DEB in the build folder: a Debian package whose dependencies
# dpkg-shlibdeps reads off the tools' shared libraries (Debian 12's runtime
# packages of VTK, TBB, GMP and MPFR; CGAL is header-only).
set(CPACK_PACKAGE_NAME geotet)
set(CPACK_PACKAGE_VENDOR "GeoTet")
set(CPACK_PACKAGE_CONTACT "GeoTet developers <geotet@invalid>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "tetrahedral meshes of geological models, for FLAC3D and ParaView")
set(CPACK_PACKAGE_DESCRIPTION "Command-line tools that check and conform triangulated geological surfaces (horizons, faults, topography), orient and label them, mesh the strata with CGAL's Mesh_3 and a sliver removal of their own, report the mesh quality and write FLAC3D and VTK grids.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_STRIP_FILES ON)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "bash-completion, man-db, make, python3")
include(CPack)
if(GEOTET_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(GEOTET_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
