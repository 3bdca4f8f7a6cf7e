# cmake --install BUILD --prefix P: a relocatable package
#   bin/ocio-tonemap                          the CLI (finds ../share/ocio-tonemap/ocio itself)
#   lib/libocio_tonemap.{a,so}                the library (ocio_tonemap::ocio_tonemap)
#   include/ocio_tonemap/{ocio_tonemap,version}.h   the public headers, and only those
#   lib/cmake/ocio_tonemap/                   find_package(ocio_tonemap 0.2 REQUIRED)
#   lib/pkgconfig/ocio_tonemap.pc             pkg-config
#   share/ocio-tonemap/ocio/                  the config (config.ocio + luts/)
# Everything goes into component "runtime" or "development"; the Python module's build
# (pip install .) installs only component "python".
include(CMakePackageConfigHelpers)
set(OTM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/ocio_tonemap)

install(TARGETS ocio-tonemap RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/ocio/ DESTINATION ${CMAKE_INSTALL_DATADIR}/ocio-tonemap/ocio
        COMPONENT runtime)

install(TARGETS ocio_tonemap EXPORT ocio_tonemapTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT development
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT development
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${PROJECT_SOURCE_DIR}/plugin/include/ocio_tonemap/ocio_tonemap.h
              ${PROJECT_BINARY_DIR}/generated/include/ocio_tonemap/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ocio_tonemap COMPONENT development)
install(EXPORT ocio_tonemapTargets NAMESPACE ocio_tonemap:: DESTINATION ${OTM_CMAKE_DIR} COMPONENT development)

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ocio_tonemapConfig.cmake.in
  ${PROJECT_BINARY_DIR}/generated/ocio_tonemapConfig.cmake INSTALL_DESTINATION ${OTM_CMAKE_DIR})
# 0.x: a minor version may change the API
write_basic_package_version_file(${PROJECT_BINARY_DIR}/generated/ocio_tonemapConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/generated/ocio_tonemapConfig.cmake
              ${PROJECT_BINARY_DIR}/generated/ocio_tonemapConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/ocio_tonemap_deps.cmake
        DESTINATION ${OTM_CMAKE_DIR} COMPONENT development)

# pkg-config: prefix relative to the .pc file, so the installed tree can move
file(RELATIVE_PATH OTM_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" OTM_PC_TO_PREFIX "${OTM_PC_TO_PREFIX}")
if(BUILD_SHARED_LIBS)
  set(OTM_PC_REQUIRES_PRIVATE "")
  set(OTM_PC_LIBS_PRIVATE "")
else()
  set(OTM_PC_REQUIRES_PRIVATE "OpenImageIO Imath")
  set(OTM_PC_LIBS_PRIVATE "-lOpenImageIO -lOpenImageIO_Util -pthread")
endif()
configure_file(${PROJECT_SOURCE_DIR}/cmake/ocio_tonemap.pc.in ${PROJECT_BINARY_DIR}/generated/ocio_tonemap.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/generated/ocio_tonemap.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig
        COMPONENT development)
