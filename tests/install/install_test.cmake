# The installed-package test (ctest InstalledPackage.MonitorsTheExampleSegment): installs the build
# into a fresh prefix, configures and builds tests/install/consumer against it alone, and runs it on
# the real example segment. cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DSEGMENT=...
# -DCXX=... -DC=... [-DLAUNCHER=...] -P install_test.cmake
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE output)
  if(NOT status EQUAL 0)
    message(FATAL_ERROR "${what} failed (${status}):\n${output}")
  endif()
  message(STATUS "${what}: ok")
  set(last_output "${output}" PARENT_SCOPE)
endfunction()

run("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(installed include/gnssguard/gnssguard.hpp lib/cmake/gnssguard/gnssguardConfig.cmake
                  lib/cmake/gnssguard/gnssguardConfigVersion.cmake lib/cmake/gnssguard/gnssguardTargets.cmake)
  if(NOT EXISTS ${prefix}/${installed})
    message(FATAL_ERROR "the install has no ${installed}")
  endif()
endforeach()
# The public headers must stand alone: no internal header is installed.
file(GLOB_RECURSE headers RELATIVE ${prefix}/include ${prefix}/include/*)
foreach(header ${headers})
  if(NOT header MATCHES "^gnssguard/[a-z_]+\\.hpp$")
    message(FATAL_ERROR "the install holds a header outside the public API: ${header}")
  endif()
endforeach()

set(launcher)
if(LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run("configure the consumer" ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/consumer -B ${WORK_DIR}/consumer
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_C_COMPILER=${C}
    ${launcher})
run("build the consumer" ${CMAKE_COMMAND} --build ${WORK_DIR}/consumer)
run("run the consumer" ${WORK_DIR}/consumer/monitor_segment ${SEGMENT})
message(STATUS "${last_output}")
file(REMOVE_RECURSE ${WORK_DIR})
