# otm_ocio: the OCIO side (plugin/src): config generation from the operator registry, naming,
# grade files, the studio merge, look recognition from the config's tags, measuring for a look,
# dynamic properties, and the host API (host.cpp, the functions marked OTM_API). OCIO, and of
# image files only a header's calibration (read_calibration: OpenImageIO).
configure_file(include/ocio_tonemap/version.h.in ${PROJECT_BINARY_DIR}/generated/include/ocio_tonemap/version.h @ONLY)
add_library(otm_ocio STATIC src/plugin.cpp src/host.cpp src/naming.cpp src/config_builder.cpp src/grades.cpp
  src/merge.cpp)
add_library(ocio_tonemap::ocio ALIAS otm_ocio)
target_include_directories(otm_ocio PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/src> $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated/include>)
target_link_libraries(otm_ocio PUBLIC otm_engine otm_fs OpenColorIO::OpenColorIO PRIVATE OpenImageIO::OpenImageIO)
target_compile_definitions(otm_ocio PRIVATE OTM_PROJECT_VERSION="${PROJECT_VERSION}"
                                            OTM_OCIO_PROFILE="${OCIO_TONEMAP_OCIO_PROFILE}")
set_target_properties(otm_ocio PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ocio_tonemap: the library hosts install and link (ocio_tonemap::ocio_tonemap, one umbrella
# header <ocio_tonemap/ocio_tonemap.h>): the objects of the layers up to otm_ocio in one library,
# static or shared (BUILD_SHARED_LIBS; shared, it exports only OTM_API). No image files (but a
# header's calibration), no command line. Its installed headers: ocio_tonemap.h and the generated version.h.
set(OTM_HOST_LAYERS otm_util otm_core otm_filters otm_metrics otm_operators otm_engine otm_fs otm_ocio)
set(_objects "")
foreach(layer IN LISTS OTM_HOST_LAYERS)
  list(APPEND _objects $<TARGET_OBJECTS:${layer}>)
endforeach()
add_library(ocio_tonemap ${_objects})
add_library(ocio_tonemap::ocio_tonemap ALIAS ocio_tonemap)
set_target_properties(ocio_tonemap PROPERTIES LINKER_LANGUAGE CXX)
target_include_directories(ocio_tonemap PUBLIC
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated/include> $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The layers' own dependencies, linked privately (for a static library they travel as link-only)
target_link_libraries(ocio_tonemap PUBLIC OpenColorIO::OpenColorIO
  PRIVATE Imath::Imath OpenImageIO::OpenImageIO OpenImageIO::OpenImageIO_Util Threads::Threads)
set_target_properties(ocio_tonemap PROPERTIES VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR} POSITION_INDEPENDENT_CODE ON
  EXPORT_NAME ocio_tonemap)
if(BUILD_SHARED_LIBS)
  # The static layers' symbols stay inside the shared library
  target_link_options(ocio_tonemap PRIVATE "LINKER:--exclude-libs,ALL")
endif()
