cmake_minimum_required(VERSION 3.25)
project(demlab VERSION 0.1.0 DESCRIPTION "Speed against accuracy in DEM contact integration"
        LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(DEMLAB_WERROR "Treat compiler warnings as errors" OFF)
option(DEMLAB_FUZZ "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
option(DEMLAB_BENCH "Build the benchmarks in bench/ (needs Google Benchmark)" ON)
include(CTest)

include(cmake/Dependencies.cmake)
include(cmake/Precompile.cmake)

# Warnings for demlab's own targets only.
add_library(demlab_warnings INTERFACE)
target_compile_options(demlab_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<BOOL:${DEMLAB_WERROR}>:-Werror>)
# GCC 12 reports false -Wrestrict, -Wstringop-overflow and -Warray-bounds
# positives inside std::string at -O2 and above (GCC bugs 105329, 105651:
# a memcpy bound "exceeds maximum object size" or a "pointer overflow" in
# char_traits::copy, inlined from string::insert or `"," + std::string`);
# they depend on inlining, so on the header order, and the precompiled
# headers made them fire in a dozen files. Off for that compiler only: the
# clang builds (asan, fuzz) keep clang's -Warray-bounds, and ASan checks
# every access at run time.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(demlab_warnings INTERFACE -Wno-restrict -Wno-stringop-overflow
                                                   -Wno-array-bounds)
endif()

configure_file(cmake/version.hpp.in ${PROJECT_BINARY_DIR}/generated/demlab_version.hpp @ONLY)

add_subdirectory(common)
add_subdirectory(reference)
add_subdirectory(dem)
add_subdirectory(studies)
add_subdirectory(cli)
# pair_style demlab for LAMMPS (lammps/, docs/lammps.md): on when Debian's
# liblammps-dev (and Open MPI) are found.
find_package(LAMMPS QUIET)
if(LAMMPS_FOUND)
  option(DEMLAB_LAMMPS "Build pair_style demlab and demlab-lammps (needs liblammps-dev)" ON)
else()
  option(DEMLAB_LAMMPS "Build pair_style demlab and demlab-lammps (needs liblammps-dev)" OFF)
  message(STATUS "LAMMPS not found (Debian: liblammps-dev libopenmpi-dev): lammps/ skipped")
endif()
if(DEMLAB_LAMMPS)
  if(NOT LAMMPS_FOUND)
    message(FATAL_ERROR "DEMLAB_LAMMPS is on but LAMMPS was not found: install liblammps-dev")
  endif()
  add_subdirectory(lammps)
endif()
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
if(DEMLAB_FUZZ)
  add_subdirectory(fuzz)
endif()
if(DEMLAB_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found (Debian: libbenchmark-dev): bench/ skipped")
  endif()
endif()
