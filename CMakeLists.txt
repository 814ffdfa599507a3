# BEDLOAD: Lagrangian bed-load sediment transport for LAMMPS.
#
# Builds, from the same style sources in src/USER-BEDLOAD:
#   libbedload.so + lmp_bedload  against Debian's installed liblammps (29Sep2021),
#                                with the headers Debian leaves out taken from the
#                                matching LAMMPS source tree;
#   bedloadplugin.so             for a LAMMPS built with the PLUGIN package
#                                (`plugin load bedloadplugin.so`);
#   test_kernels                 C++ unit tests of the physics kernels (CTest).
cmake_minimum_required(VERSION 3.16)
project(BEDLOAD VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BEDLOAD_WITH_INSTALLED_LAMMPS "Build libbedload.so and lmp_bedload against the installed liblammps" ON)
option(BEDLOAD_WITH_PLUGIN "Build bedloadplugin.so for a LAMMPS with the PLUGIN package" ON)
option(BEDLOAD_WITH_TESTS "Build the C++ unit tests" ON)
set(BEDLOAD_LAMMPS_SOURCE "" CACHE PATH
  "LAMMPS source tree matching the installed liblammps (default: third_party/lammps-*)")
set(BEDLOAD_PLUGIN_LAMMPS_SOURCE "" CACHE PATH
  "LAMMPS source tree whose headers the plugin is built against (default: BEDLOAD_LAMMPS_SOURCE)")

include(${CMAKE_SOURCE_DIR}/cmake/BedloadLammpsVersion.cmake)

if(NOT BEDLOAD_LAMMPS_SOURCE)
  file(GLOB lammps_candidates LIST_DIRECTORIES true "${CMAKE_SOURCE_DIR}/third_party/lammps-2*")
  foreach(candidate ${lammps_candidates})
    if(IS_DIRECTORY "${candidate}/src")
      set(BEDLOAD_LAMMPS_SOURCE "${candidate}")
      break()
    endif()
  endforeach()
endif()
if(NOT EXISTS "${BEDLOAD_LAMMPS_SOURCE}/src/version.h")
  message(FATAL_ERROR "No LAMMPS source tree found: run scripts/install-deps.sh "
    "or set -DBEDLOAD_LAMMPS_SOURCE=<path>")
endif()
if(NOT BEDLOAD_PLUGIN_LAMMPS_SOURCE)
  set(BEDLOAD_PLUGIN_LAMMPS_SOURCE "${BEDLOAD_LAMMPS_SOURCE}")
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(MPI REQUIRED COMPONENTS CXX)

file(GLOB BEDLOAD_STYLE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/USER-BEDLOAD/*.cpp)
set(BEDLOAD_WARNINGS -Wall -Wextra -Wno-unused-parameter)

if(BEDLOAD_WITH_INSTALLED_LAMMPS)
  find_package(LAMMPS REQUIRED)
  bedload_lammps_version(${BEDLOAD_LAMMPS_SOURCE} lammps_version)
  message(STATUS "BEDLOAD: installed liblammps with headers from ${BEDLOAD_LAMMPS_SOURCE} (${lammps_version})")

  add_library(bedload SHARED ${BEDLOAD_STYLE_SOURCES}
    src/loaders/bedload_register.cpp
    src/loaders/bedload_clear_hook.cpp
    src/loaders/bedload_capi.cpp)
  target_include_directories(bedload PUBLIC src/USER-BEDLOAD src/loaders)
  # the installed headers first; the ones Debian leaves out from the matching source
  target_include_directories(bedload SYSTEM AFTER PUBLIC ${BEDLOAD_LAMMPS_SOURCE}/src)
  target_compile_definitions(bedload PUBLIC BEDLOAD_LAMMPS_VERSION=${lammps_version})
  target_compile_options(bedload PRIVATE ${BEDLOAD_WARNINGS})
  target_link_libraries(bedload PUBLIC LAMMPS::lammps MPI::MPI_CXX Eigen3::Eigen)

  add_executable(lmp_bedload src/loaders/lmp_bedload.cpp)
  target_compile_options(lmp_bedload PRIVATE ${BEDLOAD_WARNINGS})
  # libbedload.so must come before liblammps.so in the load order (clear hook)
  target_link_libraries(lmp_bedload PRIVATE bedload)
endif()

if(BEDLOAD_WITH_PLUGIN)
  bedload_lammps_version(${BEDLOAD_PLUGIN_LAMMPS_SOURCE} plugin_lammps_version)
  message(STATUS "BEDLOAD: plugin against headers of ${BEDLOAD_PLUGIN_LAMMPS_SOURCE} (${plugin_lammps_version})")
  add_library(bedloadplugin MODULE ${BEDLOAD_STYLE_SOURCES} src/loaders/bedloadplugin.cpp)
  set_target_properties(bedloadplugin PROPERTIES PREFIX "" SUFFIX ".so")
  target_include_directories(bedloadplugin PRIVATE src/USER-BEDLOAD src/loaders
    ${BEDLOAD_PLUGIN_LAMMPS_SOURCE}/src)
  target_compile_definitions(bedloadplugin PRIVATE LAMMPS_SMALLBIG
    BEDLOAD_LAMMPS_VERSION=${plugin_lammps_version})
  target_compile_options(bedloadplugin PRIVATE ${BEDLOAD_WARNINGS})
  # the LAMMPS symbols come from the executable that loads the plugin
  target_link_libraries(bedloadplugin PRIVATE Eigen3::Eigen MPI::MPI_CXX)
endif()

if(BEDLOAD_WITH_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_executable(test_kernels tests/cpp/test_kernels.cpp tests/cpp/test_bed.cpp
                            tests/cpp/test_contact.cpp
                            tests/cpp/test_convergence.cpp tests/cpp/test_text.cpp)
  target_include_directories(test_kernels PRIVATE src/USER-BEDLOAD)
  target_compile_options(test_kernels PRIVATE ${BEDLOAD_WARNINGS})
  target_link_libraries(test_kernels PRIVATE GTest::gtest_main Eigen3::Eigen)
  include(GoogleTest)
  gtest_discover_tests(test_kernels)
endif()
