# `cmake --install <build> --prefix <prefix>`: the library (static), the public headers of
# include/gnssguard/ and the CMake package, so that an outside program does
#   find_package(gnssguard 0.1 REQUIRED)
#   target_link_libraries(program PRIVATE gnssguard::gnssguard)
# tests/install/ builds such a program against a fresh install in the suite.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS pipeline EXPORT gnssguardTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/gnssguard DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(gnssguard_package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/gnssguard)
install(EXPORT gnssguardTargets NAMESPACE gnssguard:: DESTINATION ${gnssguard_package_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/gnssguardConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/gnssguardConfig.cmake INSTALL_DESTINATION ${gnssguard_package_dir})
# 0.x: a new minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/gnssguardConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/gnssguardConfig.cmake ${PROJECT_BINARY_DIR}/gnssguardConfigVersion.cmake
        DESTINATION ${gnssguard_package_dir})
