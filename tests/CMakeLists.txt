# One test executable per module folder (tests/<module>/*_test.cpp -> test_<module>), so a failing
# module builds and runs on its own. Tests find the real segment (shipped in data/comma2k19-example)
# through GNSSGUARD_EXAMPLE_DATA.
include(GoogleTest)
set(GNSSGUARD_EXAMPLE_DATA "${CMAKE_SOURCE_DIR}/data/comma2k19-example" CACHE PATH
    "The real comma2k19 data root (holding Example_1/) the tests read")
add_library(gnssguard_test_support STATIC support/test_support.cpp)
# The tests include internal headers that include HDF5's C++ API, toml++ and CLI11, private to the
# library, so they link them themselves.
set(internal_header_libraries HDF5::HDF5 tomlplusplus::tomlplusplus CLI11::CLI11)
target_link_libraries(gnssguard_test_support PUBLIC pipeline ${internal_header_libraries})
target_include_directories(gnssguard_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(gnssguard_test_support PRIVATE $<$<CONFIG:Release>:-O1>)
target_compile_definitions(gnssguard_test_support PRIVATE
  GNSSGUARD_EXAMPLE_DATA="${GNSSGUARD_EXAMPLE_DATA}" GNSSGUARD_BIN_DIR="${CMAKE_BINARY_DIR}/bin"
  GNSSGUARD_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

# Every test executable has the same flags, so they share one precompiled header (GNSSGUARD_PCH,
# cmake/precompiled_headers.cmake), built by a target of their flags that has no test of its own.
set(test_definitions GNSSGUARD_EXAMPLE_DATA="${GNSSGUARD_EXAMPLE_DATA}" GNSSGUARD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    GNSSGUARD_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
set(test_libraries pipeline gnssguard_test_support GTest::gtest_main GTest::gmock)
# The code under test (the library, the stages) is built -O3 in Release; the test sources themselves
# are -O1 there, which compiles GoogleTest's expanded assertions faster and changes no
# result (no -ffast-math, and x86-64 has no excess precision or FMA contraction to differ).
set(test_options $<$<CONFIG:Release>:-O1>)
# GCC 12 at -O1 warns maybe-uninitialized inside Eigen's DenseStorage for vectors brace-initialised
# in a test (a false positive of its flow analysis at that level; -O3 and -O0 do not warn).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  list(APPEND test_options $<$<CONFIG:Release>:-Wno-maybe-uninitialized>)
endif()
if(GNSSGUARD_PCH)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/test_pch.cpp "// the precompiled header's own source\n")
  add_library(gnssguard_test_pch OBJECT ${CMAKE_CURRENT_BINARY_DIR}/test_pch.cpp)
  target_link_libraries(gnssguard_test_pch PRIVATE ${test_libraries})
  target_include_directories(gnssguard_test_pch PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(gnssguard_test_pch PRIVATE ${test_definitions})
  target_compile_options(gnssguard_test_pch PRIVATE ${test_options})
  target_precompile_headers(gnssguard_test_pch PRIVATE ${gnssguard_pch_test_headers})
endif()

# Suites whose SetUpTestSuite runs a whole experiment once for all their tests. ctest runs each
# discovered test in its own process, which would repeat that run per test (six paper experiments
# under ASan, about 5 CPU minutes), so each of these runs as one ctest test, one process; its gtest
# output still names every test. module:suite (a parameterised suite with its prefix).
set(gnssguard_one_process_suites pipeline:PaperExperiment experiment:TrainSweep detect:DetectStage
    reliability:OddInput reliability:Corpus/BadValue synth:Calibration synth:ProfileTree)
list(APPEND gnssguard_one_process_suites reliability:FullDisk reliability:ReadableButWrong)
list(APPEND gnssguard_one_process_suites detect:BmwM235iSuite)

file(GLOB test_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  if(NOT IS_DIRECTORY ${dir})
    continue()
  endif()
  file(GLOB test_sources CONFIGURE_DEPENDS ${dir}/*_test.cpp)
  if(NOT test_sources)
    continue()
  endif()
  get_filename_component(module ${dir} NAME)
  add_executable(test_${module} ${test_sources})
  target_link_libraries(test_${module} PRIVATE ${test_libraries})
  target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${module} PRIVATE ${test_definitions})
  target_compile_options(test_${module} PRIVATE ${test_options})
  if(GNSSGUARD_PCH)
    target_precompile_headers(test_${module} REUSE_FROM gnssguard_test_pch)
  endif()
  set(one_process_filter "")
  foreach(entry ${gnssguard_one_process_suites})
    string(REPLACE ":" ";" entry_parts ${entry})
    list(GET entry_parts 0 entry_module)
    list(GET entry_parts 1 suite)
    if(entry_module STREQUAL module)
      add_test(NAME ${suite}.AllInOneProcess COMMAND test_${module} --gtest_filter=${suite}.*)
      set_tests_properties(${suite}.AllInOneProcess PROPERTIES LABELS ${module})
      string(APPEND one_process_filter ":${suite}.*")
    endif()
  endforeach()
  if(one_process_filter)
    string(SUBSTRING ${one_process_filter} 1 -1 one_process_filter)
    gtest_discover_tests(test_${module} TEST_FILTER "-${one_process_filter}" PROPERTIES LABELS ${module} DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(test_${module} PROPERTIES LABELS ${module} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()

# The installed package, used as an outside program would (tests/install/install_test.cmake).
set(example_segment "${GNSSGUARD_EXAMPLE_DATA}/Example_1/b0c9d2329ad1606b|2018-08-02--08-34-47/40")
add_test(NAME InstalledPackage.MonitorsTheExampleSegment
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/installed-package -DSEGMENT=${example_segment}
                 -DCXX=${CMAKE_CXX_COMPILER} -DC=${CMAKE_C_COMPILER} -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.cmake)
set_tests_properties(InstalledPackage.MonitorsTheExampleSegment PROPERTIES LABELS install TIMEOUT 600)
