# Installs the C ABI as a CMake package: libmlod (SOVERSION = major), mlod.h, and
# mlodConfig.cmake + mlodConfigVersion.cmake (SameMajorVersion: the major is the ABI)
# exporting mlod::mlod. The `mlod` CLI installs itself from sdk/cli.
if(NOT TARGET mlod)
  return()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(MLOD_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/mlod CACHE STRING
    "Where mlodConfig.cmake is installed, relative to the prefix")

install(TARGETS mlod EXPORT mlodTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT mlod_runtime NAMELINK_COMPONENT mlod_development
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT mlod_development
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT mlod_runtime
  PUBLIC_HEADER DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mlod COMPONENT mlod_development
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})

install(EXPORT mlodTargets NAMESPACE mlod:: DESTINATION ${MLOD_INSTALL_CMAKEDIR} COMPONENT mlod_development)

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/mlodConfig.cmake.in
  ${PROJECT_BINARY_DIR}/mlodConfig.cmake
  INSTALL_DESTINATION ${MLOD_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/mlodConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/mlodConfig.cmake ${PROJECT_BINARY_DIR}/mlodConfigVersion.cmake
  DESTINATION ${MLOD_INSTALL_CMAKEDIR} COMPONENT mlod_development)
