# Installation and the CMake package: find_package(halleyvs CONFIG REQUIRED) then
# target_link_libraries(app PRIVATE halleyvs::halleyvs) (both libraries), halleyvs::core (what a robot loop links:
# no simulation, no nlohmann-json) or halleyvs::simulation.
include(CMakePackageConfigHelpers)

set(HALLEYVS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/halleyvs)

install(TARGETS halleyvs_core halleyvs_simulation halleyvs EXPORT halleyvsTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/halleyvs DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_BINARY_DIR}/include/halleyvs/version.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/halleyvs)
# Scenarios and baselines (data/paper-fig2.json is the paper's experiment).
install(DIRECTORY ${PROJECT_SOURCE_DIR}/data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/halleyvs)

install(EXPORT halleyvsTargets NAMESPACE halleyvs:: FILE halleyvsTargets.cmake DESTINATION ${HALLEYVS_CMAKE_DIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/halleyvsConfig.cmake.in
  ${PROJECT_BINARY_DIR}/halleyvsConfig.cmake INSTALL_DESTINATION ${HALLEYVS_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/halleyvsConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/halleyvsConfig.cmake ${PROJECT_BINARY_DIR}/halleyvsConfigVersion.cmake
  DESTINATION ${HALLEYVS_CMAKE_DIR})
