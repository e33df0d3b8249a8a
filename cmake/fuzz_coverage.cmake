# libFuzzer's coverage feedback for the sources a fuzz input's parsing runs through. With
# GNSSGUARD_BUILD_FUZZ the one sanitised clang build (cmake/sanitized.cmake) compiles the library
# once for both the sanitised tests and the fuzz targets, which link the same archive: the tests
# never call libFuzzer, and the sanitizer runtime answers the coverage hooks for them.
# Instrumented: the parser, reader and settings folders, and any other source with an option parser
# or a parse function (ManifestSection, from_manifest, parse_); the KML writer of fuzz_route's round
# trip is io/kml_route.cpp, in io/. The numerical and report code no input reaches stays uninstrumented, so the sanitised
# suite's long experiments do not pay for counters they never feed. A parser outside that rule is
# still sanitised; libFuzzer only loses its coverage feedback there.
set(gnssguard_fuzz_parser_folders core io ingest align label attack experiment stage)
# What clang 14's -fsanitize=fuzzer-no-link expands to, spelled out: as a -fsanitize kind it would
# also have to be on the precompiled header, which the uninstrumented sources share.
set(gnssguard_fuzz_coverage_flags
    -fsanitize-coverage=inline-8bit-counters,indirect-calls,trace-cmp,pc-table,stack-depth)
set(gnssguard_fuzz_reached_sources)  # sources outside the folders and the rule that an input reaches

# Marks the parser sources among `sources` (absolute paths below `library_dir`) for coverage.
function(gnssguard_instrument_parsers library_dir)
  foreach(source ${ARGN})
    file(RELATIVE_PATH relative ${library_dir} ${source})
    string(REGEX REPLACE "/.*" "" folder ${relative})
    file(STRINGS ${source} parser_lines REGEX "ManifestSection|from_manifest|parse_")
    if(folder IN_LIST gnssguard_fuzz_parser_folders OR parser_lines
       OR relative IN_LIST gnssguard_fuzz_reached_sources)
      set_property(SOURCE ${source} APPEND PROPERTY COMPILE_OPTIONS ${gnssguard_fuzz_coverage_flags})
    endif()
  endforeach()
endfunction()
