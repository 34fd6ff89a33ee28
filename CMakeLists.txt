# granrt — segregating granular flows on rough inclines: DEM, calibration, continuum.
cmake_minimum_required(VERSION 3.25)
project(granrt VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GRANRT_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(GRANRT_FUZZ "Build libFuzzer harnesses (needs clang)" OFF)
# Unity (jumbo) build of the libraries outside the DEM's hot paths: the heavy headers (toml11,
# Eigen, PETSc, HDF5) are parsed once per batch of 8 sources instead of once per source, which
# is most of a from-scratch build (the CI budget, docs/reliability.md). The DEM library is left
# out so that its kernels compile exactly as benchmarked. OFF gives one object per source (a
# faster edit-compile cycle on one file).
option(GRANRT_UNITY_BUILD "Unity-build the common, closure, continuum and calibration libraries" ON)

include(cmake/Dependencies.cmake)

# Project-wide warning flags (applied per target so that system headers stay quiet).
add_library(granrt_warnings INTERFACE)
# -Wno-restrict: GCC 12 false positive inside std::string (GCC bug 105329).
target_compile_options(granrt_warnings INTERFACE -Wall -Wextra $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(GRANRT_FUZZ)
  # Instrument the libraries for coverage-guided fuzzing (clang only).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GRANRT_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Version string with git hash, baked in at configure time.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE GRANRT_GIT_HASH
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT GRANRT_GIT_HASH)
  set(GRANRT_GIT_HASH "unknown")
endif()
configure_file(common/version.hpp.in ${CMAKE_BINARY_DIR}/generated/granrt/version.hpp @ONLY)

add_subdirectory(common)
add_subdirectory(continuum)
add_subdirectory(dem)
add_subdirectory(calibration)
add_subdirectory(app)
if(GRANRT_UNITY_BUILD)
  set_target_properties(granrt_common granrt_closures granrt_continuum granrt_calibration
    PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endif()

enable_testing()
add_subdirectory(benchmarks)
add_subdirectory(tests)
add_subdirectory(bench)
if(GRANRT_FUZZ)
  add_subdirectory(fuzz)
endif()
