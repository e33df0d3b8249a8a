# libFuzzer targets (clang only), each attacking one parser the stages use on user input:
#   fuzz_npy          the .npy parser (comma2k19 streams)
#   fuzz_manifest     TOML manifest validation: [experiment] and the resolved settings of every stage
#   fuzz_route        spoofed-route files (KML, GPX, CSV) and the KML writer round trip
#   fuzz_hdf5_schema  stage readers given HDF5 files of the wrong schema (see hdf5_schema.hpp)
# Built from the top level with -DGNSSGUARD_BUILD_FUZZ=ON -DCMAKE_CXX_COMPILER=clang++ (tests/fuzz/run.sh
# does that in build-fuzz, seeds the corpora and runs each target for FUZZ_SECONDS), or standalone:
#   CXX=clang++ cmake -S tests/fuzz -B build-fuzz && cmake --build build-fuzz --target fuzz_npy
# The targets compile their own sanitised, coverage-instrumented copy of the pipeline sources, so the
# pipeline library itself stays uninstrumented.
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
  cmake_minimum_required(VERSION 3.25)
  project(gnssguard_fuzz VERSION 0.1.0 LANGUAGES C CXX)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  find_package(HDF5 REQUIRED COMPONENTS C CXX)
  find_package(Eigen3 3.3 REQUIRED NO_MODULE)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  find_package(NLopt REQUIRED)
  find_package(fmt REQUIRED)
  find_package(tomlplusplus REQUIRED)
  find_package(pugixml REQUIRED)
  find_package(OpenSSL REQUIRED COMPONENTS Crypto)
  find_package(Boost 1.74 REQUIRED)
  set(GNSSGUARD_GIT_COMMIT "fuzz")
endif()

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "fuzz targets need clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(gnssguard_repo_dir ${CMAKE_CURRENT_SOURCE_DIR}/../..)
set(gnssguard_pipeline_dir ${gnssguard_repo_dir}/pipeline)
set(fuzz_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)

# Every pipeline source, sanitised: the manifest target resolves every stage's settings through the
# stage commands, which reach the whole library, and a hand-kept list broke the fuzz link each time a
# source started calling a new file. Coverage instrumentation (what guides libFuzzer) and -O1 go to
# the sources a fuzz input's parsing runs through: the parser, reader and settings folders, and any
# other source with an option parser or a parse function (ManifestSection, from_manifest, parse_);
# the numerical and report code no input reaches compiles sanitised at -O0, which is most of the
# build's time. A parser that lands outside that rule still links and is still sanitised; libFuzzer
# only loses its coverage feedback there. Line tables are all a sanitizer report needs.
file(GLOB_RECURSE fuzz_pipeline_sources CONFIGURE_DEPENDS ${gnssguard_pipeline_dir}/*.cpp)
set(fuzz_parser_folders core io ingest align label attack experiment stage)
set(fuzz_reached_sources synth/route_kml.cpp)  # the KML writer of fuzz_route's round trip
set(fuzz_parser_sources)
set(fuzz_unreached_sources)
foreach(source ${fuzz_pipeline_sources})
  file(RELATIVE_PATH relative ${gnssguard_pipeline_dir} ${source})
  string(REGEX REPLACE "/.*" "" folder ${relative})
  file(STRINGS ${source} parser_lines REGEX "ManifestSection|from_manifest|parse_")
  if(folder IN_LIST fuzz_parser_folders OR parser_lines OR relative IN_LIST fuzz_reached_sources)
    list(APPEND fuzz_parser_sources ${source})
  else()
    list(APPEND fuzz_unreached_sources ${source})
  endif()
endforeach()
set_source_files_properties(${gnssguard_pipeline_dir}/core/provenance.cpp PROPERTIES COMPILE_DEFINITIONS
  "GNSSGUARD_VERSION=\"${PROJECT_VERSION}\";GNSSGUARD_GIT_COMMIT=\"${GNSSGUARD_GIT_COMMIT}\"")

if(NOT DEFINED gnssguard_pch_library_headers)
  include(${gnssguard_repo_dir}/cmake/precompiled_headers.cmake)  # the standalone build
endif()
# What every fuzz object and target compiles and links with.
add_library(fuzz_pipeline_usage INTERFACE)
target_include_directories(fuzz_pipeline_usage INTERFACE ${gnssguard_pipeline_dir} ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(fuzz_pipeline_usage SYSTEM INTERFACE ${HDF5_INCLUDE_DIRS})
target_compile_definitions(fuzz_pipeline_usage INTERFACE ${HDF5_DEFINITIONS})
target_compile_options(fuzz_pipeline_usage INTERFACE ${fuzz_sanitizers} -gline-tables-only)
target_link_options(fuzz_pipeline_usage INTERFACE ${fuzz_sanitizers})
target_link_libraries(fuzz_pipeline_usage INTERFACE Eigen3::Eigen fmt::fmt OpenMP::OpenMP_CXX tomlplusplus::tomlplusplus
                      ${HDF5_CXX_LIBRARIES} ${HDF5_C_LIBRARIES} NLopt::nlopt pugixml::pugixml OpenSSL::Crypto Boost::headers)
# The two halves compile with different -O (a precompiled header must match it), so each is an
# object library with its own precompiled header; fuzz_pipeline archives both.
add_library(fuzz_parser_objects OBJECT ${fuzz_parser_sources})
target_compile_options(fuzz_parser_objects PRIVATE -O1 -fsanitize=fuzzer-no-link)
add_library(fuzz_unreached_objects OBJECT ${fuzz_unreached_sources})
target_compile_options(fuzz_unreached_objects PRIVATE -O0)
foreach(objects fuzz_parser_objects fuzz_unreached_objects)
  target_link_libraries(${objects} PRIVATE fuzz_pipeline_usage)
  target_compile_definitions(${objects} PRIVATE GNSSGUARD_SOURCE_DIR="${gnssguard_repo_dir}")
  gnssguard_precompile_library_headers(${objects})
endforeach()
add_library(fuzz_pipeline STATIC $<TARGET_OBJECTS:fuzz_parser_objects> $<TARGET_OBJECTS:fuzz_unreached_objects>)
target_link_libraries(fuzz_pipeline PUBLIC fuzz_pipeline_usage)

foreach(target npy manifest route hdf5_schema)
  add_executable(fuzz_${target} ${target}_fuzz.cpp)
  target_compile_options(fuzz_${target} PRIVATE -O1 -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${target} PRIVATE fuzz_pipeline)
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endforeach()

# Not a fuzzer: writes the schema fuzzer's seeds from ingest/align/label files of the real segment.
add_executable(fuzz_hdf5_schema_seed hdf5_schema_seed.cpp)
target_compile_options(fuzz_hdf5_schema_seed PRIVATE -O1)
target_link_libraries(fuzz_hdf5_schema_seed PRIVATE fuzz_pipeline)
target_link_options(fuzz_hdf5_schema_seed PRIVATE -fsanitize=fuzzer-no-link)
set_target_properties(fuzz_hdf5_schema_seed PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Seed corpus of the npy target in the build tree (never in the repository); run.sh seeds them all.
add_custom_target(fuzz_npy_corpus
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_corpus.sh ${CMAKE_BINARY_DIR}/corpus/npy
  COMMENT "Seeding ${CMAKE_BINARY_DIR}/corpus/npy")
