# The pipeline library: every stage, the driver and every test link it. Sources are found by glob so
# that adding a module is adding its folder; CONFIGURE_DEPENDS re-globs on each build.
file(GLOB_RECURSE pipeline_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pipeline STATIC ${pipeline_sources})
target_include_directories(pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# Only road.cpp sees the source folder (its default road definitions) and only provenance.cpp the
# commit, so a new commit rebuilds one file, and a second checkout's compiler cache hits the rest.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/synth/road.cpp PROPERTIES COMPILE_DEFINITIONS
  "GNSSGUARD_SOURCE_DIR=\"${CMAKE_SOURCE_DIR}\"")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/core/provenance.cpp PROPERTIES COMPILE_DEFINITIONS
  "GNSSGUARD_VERSION=\"${PROJECT_VERSION}\";GNSSGUARD_GIT_COMMIT=\"${GNSSGUARD_GIT_COMMIT}\"")
target_include_directories(pipeline SYSTEM PUBLIC ${HDF5_INCLUDE_DIRS})
target_link_libraries(pipeline
  PUBLIC Eigen3::Eigen fmt::fmt CLI11::CLI11 OpenMP::OpenMP_CXX ${HDF5_CXX_LIBRARIES} ${HDF5_C_LIBRARIES}
         tomlplusplus::tomlplusplus gnssguard_build_flags
  PRIVATE NLopt::nlopt pugixml::pugixml OpenSSL::Crypto Boost::headers)
target_compile_definitions(pipeline PUBLIC ${HDF5_DEFINITIONS})
