# libFuzzer targets (clang only), each attacking one parser the stages use on user input:
#   fuzz_npy          the .npy parser (comma2k19 streams)
#   fuzz_manifest     TOML manifest validation: [experiment] and the resolved settings of every stage
#   fuzz_route        spoofed-route files (KML, GPX, CSV) and the KML writer round trip
#   fuzz_hdf5_schema  stage readers given HDF5 files of the wrong schema (see hdf5_schema.hpp)
#   fuzz_csv          the CSV drive reader: table, numbers, times, sample selection (seeds: csv_seeds/)
# Part of the one sanitised build (cmake -C cmake/sanitized.cmake; tests/fuzz/run.sh configures it,
# seeds the corpora and runs each target for FUZZ_SECONDS): the targets link the same sanitised
# pipeline archive as the sanitised tests, whose parser sources carry libFuzzer's coverage
# (cmake/fuzz_coverage.cmake), so nothing of the library compiles twice, and the linker takes from
# the archive only what each target's parser reaches.
foreach(target npy manifest route hdf5_schema csv)
  add_executable(fuzz_${target} ${target}_fuzz.cpp)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${target} PRIVATE pipeline HDF5::HDF5 tomlplusplus::tomlplusplus)
  target_include_directories(fuzz_${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(fuzz_${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endforeach()

# Not a fuzzer: writes the schema fuzzer's seeds from ingest/align/label files of the real segment.
add_executable(fuzz_hdf5_schema_seed hdf5_schema_seed.cpp)
target_link_libraries(fuzz_hdf5_schema_seed PRIVATE pipeline HDF5::HDF5 tomlplusplus::tomlplusplus)
target_include_directories(fuzz_hdf5_schema_seed PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
set_target_properties(fuzz_hdf5_schema_seed PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# Seed corpus of the npy target in the build tree (never in the repository); run.sh seeds them all.
add_custom_target(fuzz_npy_corpus
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/make_corpus.sh ${CMAKE_BINARY_DIR}/corpus/npy
  COMMENT "Seeding ${CMAKE_BINARY_DIR}/corpus/npy")
