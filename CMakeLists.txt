# BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.
#
# Builds, from the same style sources in src/USER-BEDLOAD:
#   bedloadplugin.so             for a LAMMPS built with the PLUGIN package
#                                (`plugin load bedloadplugin.so`, or LAMMPS_PLUGIN_PATH),
#                                against that LAMMPS's source tree (-DLAMMPS_SOURCE_DIR) or
#                                its installed headers (find_package(LAMMPS));
#   libbedload.so + lmp_bedload  against an installed liblammps (Debian's 29Sep2021), the
#                                headers it leaves out taken from the matching source tree;
#   test_kernels                 C++ unit tests of the physics kernels (CTest), when
#                                GoogleTest is found.
# Nothing but CMake, a C++17 compiler, MPI and Eigen is needed:
#   cmake -S . -B build -DLAMMPS_SOURCE_DIR=/path/to/lammps && cmake --build build
cmake_minimum_required(VERSION 3.16)
project(BEDLOAD VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)

set(BEDLOAD_WITH_INSTALLED_LAMMPS AUTO CACHE STRING
  "Build libbedload.so and lmp_bedload against an installed liblammps (AUTO: if one is found)")
set_property(CACHE BEDLOAD_WITH_INSTALLED_LAMMPS PROPERTY STRINGS AUTO ON OFF)
option(BEDLOAD_WITH_PLUGIN "Build bedloadplugin.so for a LAMMPS with the PLUGIN package" ON)
set(BEDLOAD_WITH_TESTS AUTO CACHE STRING "Build the C++ unit tests (AUTO: if GoogleTest is found)")
set_property(CACHE BEDLOAD_WITH_TESTS PROPERTY STRINGS AUTO ON OFF)
set(LAMMPS_SOURCE_DIR "" CACHE PATH
  "LAMMPS source tree (the folder with src/ and cmake/) of the LAMMPS the styles are built for")
# the names of earlier versions of this file
foreach(old BEDLOAD_PLUGIN_LAMMPS_SOURCE BEDLOAD_LAMMPS_SOURCE)
  if(NOT LAMMPS_SOURCE_DIR AND ${old})
    set(LAMMPS_SOURCE_DIR "${${old}}")
  endif()
endforeach()
# else the environment (the presets of CMakePresets.json rely on it); kept in the cache
if(NOT LAMMPS_SOURCE_DIR AND NOT "$ENV{LAMMPS_SOURCE_DIR}" STREQUAL "")
  set_property(CACHE LAMMPS_SOURCE_DIR PROPERTY VALUE "$ENV{LAMMPS_SOURCE_DIR}")
endif()
# must match the LAMMPS the plugin is loaded into (its -DLAMMPS_SIZES)
set(LAMMPS_SIZES smallbig CACHE STRING "LAMMPS integer sizes: smallbig, bigbig or smallsmall")
set(lammps_sizes_values smallbig bigbig smallsmall)
set_property(CACHE LAMMPS_SIZES PROPERTY STRINGS ${lammps_sizes_values})
if(NOT LAMMPS_SIZES IN_LIST lammps_sizes_values)
  message(FATAL_ERROR "LAMMPS_SIZES is '${LAMMPS_SIZES}'; valid: ${lammps_sizes_values}")
endif()
string(TOUPPER "LAMMPS_${LAMMPS_SIZES}" lammps_sizes_define)

include(${CMAKE_SOURCE_DIR}/cmake/BedloadLammpsVersion.cmake)

if(LAMMPS_SOURCE_DIR AND NOT EXISTS "${LAMMPS_SOURCE_DIR}/src/version.h")
  message(FATAL_ERROR "LAMMPS_SOURCE_DIR=${LAMMPS_SOURCE_DIR} is not a LAMMPS source tree "
    "(no src/version.h)")
endif()
if(NOT BEDLOAD_WITH_INSTALLED_LAMMPS STREQUAL "OFF")
  if(BEDLOAD_WITH_INSTALLED_LAMMPS STREQUAL "ON")
    find_package(LAMMPS REQUIRED)
  else()
    find_package(LAMMPS QUIET)
  endif()
endif()
# headers the styles need beyond those every LAMMPS installs (Debian's liblammps-dev lacks them)
set(bedload_lammps_headers version.h neigh_request.h compute_chunk_atom.h fmt/format.h)
set(installed_lammps_include "")
if(LAMMPS_FOUND)
  get_target_property(installed_lammps_include LAMMPS::lammps INTERFACE_INCLUDE_DIRECTORIES)
endif()
# bedload_headers_dir(<out-var>): where the LAMMPS headers of a build come from: the source
# tree, else the installed headers when they are complete
function(bedload_headers_dir out_var)
  if(LAMMPS_SOURCE_DIR)
    set(${out_var} "${LAMMPS_SOURCE_DIR}/src" PARENT_SCOPE)
    return()
  endif()
  foreach(dir ${installed_lammps_include})
    set(complete TRUE)
    foreach(header ${bedload_lammps_headers})
      if(NOT EXISTS "${dir}/${header}")
        set(complete FALSE)
      endif()
    endforeach()
    if(complete)
      set(${out_var} "${dir}" PARENT_SCOPE)
      return()
    endif()
  endforeach()
  set(${out_var} "" PARENT_SCOPE)
endfunction()
bedload_headers_dir(bedload_lammps_src)
if(bedload_lammps_src STREQUAL "")
  message(FATAL_ERROR "No LAMMPS headers: set -DLAMMPS_SOURCE_DIR=<LAMMPS source tree> "
    "(the tree your LAMMPS was built from; on Debian, scripts/lammps-source.sh fetches the one "
    "that matches liblammps; the presets of CMakePresets.json read the environment variable "
    "LAMMPS_SOURCE_DIR), or install a LAMMPS whose installed headers include "
    "${bedload_lammps_headers}")
endif()
if(EXISTS "${bedload_lammps_src}/version.h")
  bedload_lammps_version("${bedload_lammps_src}/.." lammps_version)
else()
  set(lammps_version "${LAMMPS_VERSION}")
endif()
# lmp_bedload links the installed liblammps: its headers must be of the same version
if(LAMMPS_FOUND AND NOT LAMMPS_VERSION STREQUAL lammps_version)
  if(BEDLOAD_WITH_INSTALLED_LAMMPS STREQUAL "ON")
    message(FATAL_ERROR "The installed liblammps is ${LAMMPS_VERSION} but the headers in "
      "${bedload_lammps_src} are of ${lammps_version}: point LAMMPS_SOURCE_DIR at the "
      "installed version's source, or set BEDLOAD_WITH_INSTALLED_LAMMPS=OFF")
  endif()
  message(STATUS "BEDLOAD: the installed liblammps (${LAMMPS_VERSION}) is not the LAMMPS of "
    "${bedload_lammps_src} (${lammps_version}): lmp_bedload and libbedload.so are not built")
  set(LAMMPS_FOUND FALSE)
  set(installed_lammps_reported TRUE)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(MPI REQUIRED COMPONENTS CXX)

file(GLOB BEDLOAD_STYLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/USER-BEDLOAD/*.cpp)
set(BEDLOAD_WARNINGS -Wall -Wextra -Wno-unused-parameter)
# No errno from the math functions (the styles never read it): so the compiler vectorizes
# sqrt in the loops over grains (bedload_drag_lanes.h). Results are the same: only errno
# is not set. A LAMMPS built with the styles in-tree uses its own flags.
set(BEDLOAD_CXX_OPTIONS ${BEDLOAD_WARNINGS})
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  list(APPEND BEDLOAD_CXX_OPTIONS -fno-math-errno)
endif()

# lmp_bedload's start-up hooks (src/loaders/bedload_hooks.cpp) know 29Sep2021's liblammps only
if(LAMMPS_FOUND AND NOT lammps_version STREQUAL "20210929")
  message(STATUS "BEDLOAD: lmp_bedload is made for Debian's liblammps 29Sep2021, not "
    "${lammps_version}: build the plugin (and use LAMMPS_PLUGIN_PATH) instead")
  set(LAMMPS_FOUND FALSE)
  set(installed_lammps_reported TRUE)
endif()
if(LAMMPS_FOUND)
  message(STATUS "BEDLOAD: lmp_bedload against the installed liblammps ${LAMMPS_VERSION}, "
    "headers it lacks from ${bedload_lammps_src} (${lammps_version})")

  add_library(bedload SHARED ${BEDLOAD_STYLE_SOURCES}
    src/loaders/bedload_register.cpp
    src/loaders/bedload_hooks.cpp
    src/loaders/bedload_capi.cpp
    src/loaders/bedload_kernels_capi.cpp)
  target_include_directories(bedload PUBLIC src/USER-BEDLOAD src/loaders)
  # the installed headers first; the ones Debian leaves out from the matching source
  target_include_directories(bedload SYSTEM AFTER PUBLIC ${bedload_lammps_src})
  target_compile_definitions(bedload PUBLIC BEDLOAD_LAMMPS_VERSION=${lammps_version})
  target_compile_options(bedload PRIVATE ${BEDLOAD_CXX_OPTIONS})
  target_link_libraries(bedload PUBLIC LAMMPS::lammps MPI::MPI_CXX Eigen3::Eigen)

  add_executable(lmp_bedload src/loaders/lmp_bedload.cpp)
  target_compile_options(lmp_bedload PRIVATE ${BEDLOAD_CXX_OPTIONS})
  # libbedload.so must come before liblammps.so in the load order (clear hook)
  target_link_libraries(lmp_bedload PRIVATE bedload)
  set_target_properties(lmp_bedload PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
  install(TARGETS lmp_bedload bedload
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
elseif(BEDLOAD_WITH_INSTALLED_LAMMPS STREQUAL "AUTO" AND NOT installed_lammps_reported)
  message(STATUS "BEDLOAD: no installed liblammps found: lmp_bedload and libbedload.so are not built")
endif()

if(BEDLOAD_WITH_PLUGIN)
  message(STATUS "BEDLOAD: bedloadplugin.so against the headers in ${bedload_lammps_src} "
    "(LAMMPS ${lammps_version}, ${LAMMPS_SIZES})")
  add_library(bedloadplugin MODULE ${BEDLOAD_STYLE_SOURCES} src/loaders/bedloadplugin.cpp)
  set_target_properties(bedloadplugin PROPERTIES PREFIX "" SUFFIX ".so")
  target_include_directories(bedloadplugin PRIVATE src/USER-BEDLOAD src/loaders
    ${bedload_lammps_src})
  target_compile_definitions(bedloadplugin PRIVATE ${lammps_sizes_define}
    BEDLOAD_LAMMPS_VERSION=${lammps_version})
  target_compile_options(bedloadplugin PRIVATE ${BEDLOAD_CXX_OPTIONS})
  # the LAMMPS symbols come from the executable that loads the plugin
  target_link_libraries(bedloadplugin PRIVATE Eigen3::Eigen MPI::MPI_CXX)
  # LAMMPS (since 2022) loads every *plugin.so in the folders of LAMMPS_PLUGIN_PATH at start
  install(TARGETS bedloadplugin LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/bedload)
endif()

if(BEDLOAD_WITH_TESTS STREQUAL "ON")
  find_package(GTest REQUIRED)
elseif(BEDLOAD_WITH_TESTS STREQUAL "AUTO")
  find_package(GTest QUIET)
endif()
if(GTest_FOUND AND NOT BEDLOAD_WITH_TESTS STREQUAL "OFF")
  enable_testing()
  add_executable(test_kernels tests/cpp/test_kernels.cpp tests/cpp/test_bed.cpp
                            tests/cpp/test_contact.cpp tests/cpp/test_wall_step.cpp
                            tests/cpp/test_shared_kernels.cpp tests/cpp/test_fluid_models.cpp
                            tests/cpp/test_convergence.cpp tests/cpp/test_text.cpp
                            tests/cpp/test_drag_lanes.cpp tests/cpp/test_friction.cpp)
  target_include_directories(test_kernels PRIVATE src/USER-BEDLOAD)
  target_compile_options(test_kernels PRIVATE ${BEDLOAD_CXX_OPTIONS})
  target_link_libraries(test_kernels PRIVATE GTest::gtest_main Eigen3::Eigen)
  include(GoogleTest)
  gtest_discover_tests(test_kernels)
endif()

install(DIRECTORY potentials examples DESTINATION ${CMAKE_INSTALL_DATADIR}/bedload
  PATTERN "log.lammps" EXCLUDE PATTERN "*.dump" EXCLUDE)
install(DIRECTORY doc/ DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(FILES README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
