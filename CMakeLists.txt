cmake_minimum_required(VERSION 3.20)
project(plexus VERSION 0.1.0 LANGUAGES CXX)

# Release by default: a walking robot's perception is judged at -O2, and so are our benchmarks.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PLEXUS_BUILD_TESTS "Build the GoogleTest suites" ON)
option(PLEXUS_BUILD_BENCH "Build the Google Benchmark suites" ON)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Never target the build machine: Debian's PCL is built for generic x86-64, and code built for
# another instruction set mixes Eigen alignments and crashes inside PCL (VoxelGrid,
# SACSegmentation). The few loops with a wider instruction set choose it at run time, per
# function (plexus/cpu.hpp).
add_compile_options(-Wall -Wextra -Wpedantic)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# The build tree mirrors the install tree, so bin/plexus finds ../lib/plexus/plugins in both.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(PLEXUS_PLUGIN_OUTPUT_DIR ${PROJECT_BINARY_DIR}/lib/plexus/plugins)
include(GNUInstallDirs)
set(PLEXUS_INSTALL_PLUGIN_DIR ${CMAKE_INSTALL_LIBDIR}/plexus/plugins)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Threads REQUIRED)
# Debian's VTK (reached through PCL's io component) names MPI::MPI_C in the link interface of
# its VTK::mpi target without finding MPI itself. Nothing here uses VTK's MPI module: an empty
# stand-in keeps CMake's generate step from failing when a target links pcl_io.
find_package(MPI QUIET COMPONENTS C)
if(NOT TARGET MPI::MPI_C)
  add_library(MPI::MPI_C INTERFACE IMPORTED)
endif()
find_package(PCL 1.13 REQUIRED COMPONENTS common io filters kdtree search sample_consensus segmentation features octree)

include(cmake/PlexusPlugin.cmake)
include(cmake/PlexusFuzz.cmake)
include(cmake/PlexusSanitize.cmake)
if(PLEXUS_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
include(cmake/PlexusBench.cmake)

if(PLEXUS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(cmake/PlexusTest.cmake)
endif()

add_subdirectory(framework)
add_subdirectory(cli)
add_subdirectory(plugins)
add_subdirectory(fuzz)
if(PLEXUS_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(PLEXUS_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(cmake/PlexusInstall.cmake)
plexus_sanitize_plugins()
