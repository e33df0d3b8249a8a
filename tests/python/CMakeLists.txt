# The Python module's pytest suite (label python), with the C++ program whose scores it compares
# the module's with; python/CMakeLists.txt adds this folder when it builds the module.
add_executable(write_api_scores write_api_scores.cpp)
target_link_libraries(write_api_scores PRIVATE pipeline)
set(example_segment "${GNSSGUARD_EXAMPLE_DATA}/Example_1/b0c9d2329ad1606b|2018-08-02--08-34-47/40")
set(python_test_environment
    PYTHONPATH=${CMAKE_BINARY_DIR}/python
    GNSSGUARD_EXAMPLE_SEGMENT=${example_segment}
    GNSSGUARD_WRITE_API_SCORES=$<TARGET_FILE:write_api_scores>
    GNSSGUARD_BIN_DIR=${CMAKE_BINARY_DIR}/bin
    GNSSGUARD_SOURCE_DIR=${CMAKE_SOURCE_DIR}
    MPLBACKEND=Agg)
add_test(NAME Python.ModuleSuite
         COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR})
set_tests_properties(Python.ModuleSuite PROPERTIES LABELS python TIMEOUT 120
                     ENVIRONMENT "${python_test_environment}")
