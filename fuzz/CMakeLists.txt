# libFuzzer targets (clang only): fuzz_npy attacks the .npy parser. Used from the top-level build
# with -DGNSSGUARD_BUILD_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++, or standalone:
#   CXX=clang++ cmake -S fuzz -B build-fuzz && cmake --build build-fuzz --target fuzz_npy
#   cmake --build build-fuzz --target fuzz_npy_corpus && build-fuzz/fuzz_npy -max_total_time=60 \
#     -dict=fuzz/npy.dict build-fuzz/corpus/npy
# It compiles its own sanitised copy of the few pipeline sources it needs, so the pipeline library
# itself stays uninstrumented.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.25)
  project(gnssguard_fuzz LANGUAGES CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  find_package(fmt REQUIRED)
endif()

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "fuzz targets need clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(gnssguard_pipeline_dir ${CMAKE_CURRENT_SOURCE_DIR}/../pipeline)
set(fuzz_flags -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

add_executable(fuzz_npy npy_fuzz.cpp ${gnssguard_pipeline_dir}/io/npy.cpp ${gnssguard_pipeline_dir}/core/error.cpp)
target_include_directories(fuzz_npy PRIVATE ${gnssguard_pipeline_dir})
target_compile_options(fuzz_npy PRIVATE ${fuzz_flags} -g -O1)
target_link_options(fuzz_npy PRIVATE ${fuzz_flags})
target_link_libraries(fuzz_npy PRIVATE Eigen3::Eigen fmt::fmt)
set_target_properties(fuzz_npy PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Seed corpus in the build tree (never in the repository).
add_custom_target(fuzz_npy_corpus
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_corpus.sh ${CMAKE_BINARY_DIR}/corpus/npy
  COMMENT "Seeding ${CMAKE_BINARY_DIR}/corpus/npy")
