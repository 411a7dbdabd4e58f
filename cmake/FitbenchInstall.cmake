# `cmake --install`: the libraries (static), public headers, the fitbench
# executable, the data under share/fitbench (scenes, the robot URDF, suites, the
# report script) and a relocatable CMake package with two components:
#   controllers  fitbench::common, fitbench::controllers (Eigen, KDL, urdfdom; no Bullet)
#   bench        fitbench::meshes, fitbench::scenes, fitbench::bench (Bullet and the rest)
include(CMakePackageConfigHelpers)
set(FITBENCH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/fitbench)
set(FITBENCH_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/fitbench)

install(TARGETS fitbench_common fitbench_controllers fitbench_plugin EXPORT fitbench-controllers
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS fitbench_meshes fitbench_scenes fitbench_bench EXPORT fitbench-bench
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS fitbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(_module common controllers meshes scenes bench)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${_module}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
foreach(_component controllers bench)
  install(EXPORT fitbench-${_component} NAMESPACE fitbench:: DESTINATION ${FITBENCH_CMAKE_DIR}
          FILE fitbench-${_component}-targets.cmake)
endforeach()

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/fitbenchConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/fitbenchConfig.cmake INSTALL_DESTINATION ${FITBENCH_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fitbenchConfigVersion.cmake VERSION ${PROJECT_VERSION}
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fitbenchConfig.cmake ${PROJECT_BINARY_DIR}/fitbenchConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FitbenchImportedTargets.cmake
        DESTINATION ${FITBENCH_CMAKE_DIR})

install(DIRECTORY ${PROJECT_SOURCE_DIR}/scenes/ DESTINATION ${FITBENCH_INSTALL_DATADIR}/scenes
        FILES_MATCHING PATTERN "*.yaml" PATTERN "*.urdf" PATTERN "src" EXCLUDE PATTERN "include" EXCLUDE)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/bench/suites/ DESTINATION ${FITBENCH_INSTALL_DATADIR}/bench/suites
        FILES_MATCHING PATTERN "*.yaml")
install(FILES ${PROJECT_SOURCE_DIR}/tools/report.py DESTINATION ${FITBENCH_INSTALL_DATADIR}/tools)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/tools/outcome_table.py DESTINATION ${FITBENCH_INSTALL_DATADIR}/tools)
install(FILES ${PROJECT_SOURCE_DIR}/bench/replay/viewer.js DESTINATION ${FITBENCH_INSTALL_DATADIR}/bench/replay)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/examples/ DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)

# `cpack -G DEB` in the build directory: a Debian package of the same install.
set(CPACK_PACKAGE_NAME fitbench)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_CONTACT "fitbench developers")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "benchmark of force controllers for contact-rich robotic assembly")
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libeigen3-dev, liborocos-kdl-dev, libkdl-parser-dev, liburdfdom-dev, liburdfdom-headers-dev, libbullet-dev, libbullet-extras-dev, libassimp-dev, libyaml-cpp-dev, libcli11-dev, libsqlite3-dev")
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
include(CPack)
