# Initial cache of the one sanitised build (make test-asan, make test-fuzz, make fuzz; `cmake -C
# cmake/sanitized.cmake -S . -B build-asan`): clang with ASan+UBSan, the GoogleTest suite and the
# libFuzzer targets in one tree, so the library compiles once for the sanitised tests and the fuzz
# targets. Debug keeps asserts on; -O1 with line tables only (all a sanitizer report needs) keeps
# the build quick.
set(CMAKE_BUILD_TYPE Debug CACHE STRING "")
set(CMAKE_C_COMPILER clang CACHE STRING "")
set(CMAKE_CXX_COMPILER clang++ CACHE STRING "")
set(CMAKE_C_FLAGS_DEBUG "-O1 -gline-tables-only" CACHE STRING "")
set(CMAKE_CXX_FLAGS_DEBUG "-O1 -gline-tables-only" CACHE STRING "")
set(GNSSGUARD_SANITIZE ON CACHE BOOL "")
set(GNSSGUARD_BUILD_FUZZ ON CACHE BOOL "")
set(GNSSGUARD_BUILD_TESTS ON CACHE BOOL "")
set(GNSSGUARD_BUILD_BENCH OFF CACHE BOOL "")
