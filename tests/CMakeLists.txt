# One test executable per module folder (tests/<module>/*_test.cpp -> test_<module>), so a failing
# module builds and runs on its own. Tests find the real segment through GNSSGUARD_SHARED_DATA.
include(GoogleTest)
set(GNSSGUARD_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Folder holding comma2k19/ for tests")
add_library(gnssguard_test_support STATIC support/test_support.cpp)
target_link_libraries(gnssguard_test_support PUBLIC pipeline)
target_include_directories(gnssguard_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(gnssguard_test_support PRIVATE
  GNSSGUARD_SHARED_DATA="${GNSSGUARD_SHARED_DATA}" GNSSGUARD_BIN_DIR="${CMAKE_BINARY_DIR}/bin")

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
  target_link_libraries(test_${module} PRIVATE pipeline gnssguard_test_support GTest::gtest_main GTest::gmock)
  target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${module} PRIVATE
    GNSSGUARD_SHARED_DATA="${GNSSGUARD_SHARED_DATA}" GNSSGUARD_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    GNSSGUARD_BIN_DIR="${CMAKE_BINARY_DIR}/bin")
  gtest_discover_tests(test_${module} PROPERTIES LABELS ${module} DISCOVERY_TIMEOUT 60)
endforeach()
