# The Python module `gnssguard` (pybind11) over the public API of include/gnssguard/, built into
# build/python/ so that PYTHONPATH=build/python python3 -c "import gnssguard" works (docs/python.md).
# Without pybind11 the module is skipped, not the build: scripts/install-deps.sh installs it.

# A sanitised module would need a sanitised interpreter to load it; that build tests the C++.
if(GNSSGUARD_SANITIZE)
  message(STATUS "gnssguard: the Python module is not built with GNSSGUARD_SANITIZE")
  return()
endif()

# The interpreter: the first python3 on PATH that has NumPy and pytest, which the tests need (an
# interpreter ahead of Debian's, pyenv's say, may lack them); -DPython_EXECUTABLE=... overrides.
function(gnssguard_python_with_test_modules result candidate)
  execute_process(COMMAND ${candidate} -c "import numpy, pytest" RESULT_VARIABLE status
                  OUTPUT_QUIET ERROR_QUIET)
  if(NOT status EQUAL 0)
    set(${result} FALSE PARENT_SCOPE)
  endif()
endfunction()
if(NOT Python_EXECUTABLE)
  find_program(GNSSGUARD_PYTHON NAMES python3 VALIDATOR gnssguard_python_with_test_modules)
  if(GNSSGUARD_PYTHON)
    set(Python_EXECUTABLE ${GNSSGUARD_PYTHON})
  endif()
endif()
set(PYBIND11_FINDPYTHON ON)  # CMake's FindPython (Python_EXECUTABLE), not pybind11's older finder
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(STATUS "gnssguard: pybind11 not found (Debian pybind11-dev, python3-dev): the Python module "
                 "and its tests are skipped")
  return()
endif()

# A shared module cannot hold the non-PIC (PIE) objects of a static library; the library is
# compiled position-independent once for the stages, tests and module alike (docs/python.md).
set_target_properties(pipeline PROPERTIES POSITION_INDEPENDENT_CODE ON)

# NO_EXTRAS: no link-time optimisation or stripping, so the module links the library's objects as
# the stages do and a rebuild stays an incremental one.
pybind11_add_module(gnssguard_python MODULE NO_EXTRAS gnssguard_module.cpp)
set_target_properties(gnssguard_python PROPERTIES OUTPUT_NAME gnssguard
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(gnssguard_python PRIVATE pipeline)

if(GNSSGUARD_BUILD_TESTS)
  add_subdirectory(${PROJECT_SOURCE_DIR}/tests/python ${CMAKE_BINARY_DIR}/tests/python)
endif()
