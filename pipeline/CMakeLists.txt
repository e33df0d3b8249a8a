# The pipeline library: every stage, the driver and every test link it. Sources are found by glob so
# that adding a module is adding its folder; CONFIGURE_DEPENDS re-globs on each build. Installed as
# gnssguard::gnssguard (cmake/install.cmake) with the public headers of include/gnssguard/, which
# pipeline/api/ implements; every other header here is internal.
file(GLOB_RECURSE pipeline_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(pipeline STATIC ${pipeline_sources})
add_library(gnssguard::gnssguard ALIAS pipeline)
set_target_properties(pipeline PROPERTIES OUTPUT_NAME gnssguard EXPORT_NAME gnssguard)
if(GNSSGUARD_BUILD_FUZZ)
  gnssguard_instrument_parsers(${CMAKE_CURRENT_SOURCE_DIR} ${pipeline_sources})  # cmake/fuzz_coverage.cmake
endif()
# The internal headers are for the programs of this tree only; an installed program sees include/.
target_include_directories(pipeline PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                           $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
# Only road.cpp sees the source folder (its default road definitions) and only provenance.cpp the
# commit, so a new commit rebuilds one file, and a second checkout's compiler cache hits the rest.
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/synth/road.cpp PROPERTIES COMPILE_DEFINITIONS
  "GNSSGUARD_SOURCE_DIR=\"${CMAKE_SOURCE_DIR}\"")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/core/provenance.cpp PROPERTIES COMPILE_DEFINITIONS
  "GNSSGUARD_VERSION=\"${PROJECT_VERSION}\";GNSSGUARD_GIT_COMMIT=\"${GNSSGUARD_GIT_COMMIT}\"")
# HDF5, toml++ and CLI11 are private: no public header names them. The programs of this tree whose
# sources (or the internal headers they include) use them link them themselves. A static library
# still needs its private libraries at link time: the export lists them as $<LINK_ONLY:...> and
# gnssguardConfig.cmake finds them.
target_link_libraries(pipeline
  PUBLIC Eigen3::Eigen fmt::fmt OpenMP::OpenMP_CXX $<BUILD_INTERFACE:gnssguard_build_flags>
  PRIVATE HDF5::HDF5 tomlplusplus::tomlplusplus CLI11::CLI11 NLopt::nlopt pugixml::pugixml OpenSSL::Crypto
          Boost::headers)
