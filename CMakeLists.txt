# gnssguard: one build for the pipeline library, the stage executables, tests and benchmarks.
cmake_minimum_required(VERSION 3.25)
project(gnssguard VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(GNSSGUARD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GNSSGUARD_WERROR "Treat compiler warnings as errors" OFF)
option(GNSSGUARD_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GNSSGUARD_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(GNSSGUARD_BUILD_FUZZ "Build libFuzzer targets (needs clang and GNSSGUARD_SANITIZE)" OFF)
if(GNSSGUARD_BUILD_FUZZ AND NOT (CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND GNSSGUARD_SANITIZE))
  message(FATAL_ERROR "GNSSGUARD_BUILD_FUZZ needs clang and GNSSGUARD_SANITIZE: "
                      "configure with -C cmake/sanitized.cmake")
endif()

find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(pugixml REQUIRED)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
find_package(Boost 1.74 REQUIRED)  # header-only Boost.Math: chi-square, normal and Poisson bounds (stats/distributions)

include(cmake/warnings.cmake)
include(cmake/precompiled_headers.cmake)  # GNSSGUARD_PCH: on for a build without a compiler cache (CI)
include(cmake/fuzz_coverage.cmake)

execute_process(COMMAND git rev-parse --short=12 HEAD
                WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE GNSSGUARD_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET)
if(NOT GNSSGUARD_GIT_COMMIT)
  set(GNSSGUARD_GIT_COMMIT "unknown")
endif()

add_subdirectory(pipeline)
gnssguard_precompile_library_headers(pipeline)
add_subdirectory(stages)
include(cmake/install.cmake)  # cmake --install: the library, include/gnssguard/ and the CMake package

if(GNSSGUARD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(GNSSGUARD_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
add_subdirectory(python)  # the Python module over the public API (skipped without pybind11), its tests
if(GNSSGUARD_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)  # the sanitised build (cmake/sanitized.cmake); tests/fuzz/run.sh runs them
endif()
