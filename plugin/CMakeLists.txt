# otm_ocio: the OCIO adapter (the plugin): config generation from the operator registry, look
# recognition from the config's tags, measuring for a look, dynamic properties. OCIO only.
add_library(otm_ocio STATIC src/plugin.cpp ../src/config/naming.cpp ../src/config/config_builder.cpp
  ../src/config/grades.cpp ../src/config/merge.cpp)
add_library(ocio_tonemap::ocio ALIAS otm_ocio)
target_include_directories(otm_ocio PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(otm_ocio PUBLIC otm_ops OpenColorIO::OpenColorIO)
target_compile_definitions(otm_ocio PRIVATE OTM_PROJECT_VERSION="${PROJECT_VERSION}"
                                            OTM_OCIO_PROFILE="${OCIO_TONEMAP_OCIO_PROFILE}")
set_target_properties(otm_ocio PROPERTIES POSITION_INDEPENDENT_CODE ON)

# otm_image: image files, the spatial steps (bloom, night blur), the auto policy, the pipeline.
add_library(otm_image STATIC src/bloom.cpp src/bloom_pocketfft.cpp src/night.cpp src/auto.cpp
  ../src/io/image_io.cpp ../src/io/preflight.cpp ../src/io/sequence.cpp ../src/pipeline/pipeline.cpp
  ../src/pipeline/banded.cpp)
add_library(ocio_tonemap::image ALIAS otm_image)
target_include_directories(otm_image PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(otm_image PUBLIC otm_ops OpenImageIO::OpenImageIO OpenEXR::OpenEXR)
# pocketfft (BSD-3, header-only, vendored): a system include, so that its code is not held to our warnings
target_include_directories(otm_image SYSTEM PRIVATE ${PROJECT_SOURCE_DIR}/third_party/pocketfft)
set_target_properties(otm_image PROPERTIES POSITION_INDEPENDENT_CODE ON)

# ocio_tonemap: the library hosts install and link (ocio_tonemap::ocio_tonemap, one umbrella
# header <ocio_tonemap/ocio_tonemap.h>). The host API (src/host.cpp) and the objects of otm_ops
# and otm_ocio in one library, static or shared (BUILD_SHARED_LIBS; shared, it exports only
# OTM_API). Its installed headers: ocio_tonemap.h and the generated version.h.
configure_file(include/ocio_tonemap/version.h.in ${PROJECT_BINARY_DIR}/generated/include/ocio_tonemap/version.h @ONLY)
add_library(ocio_tonemap src/host.cpp $<TARGET_OBJECTS:otm_ops> $<TARGET_OBJECTS:otm_ocio>)
add_library(ocio_tonemap::ocio_tonemap ALIAS ocio_tonemap)
target_include_directories(ocio_tonemap PUBLIC
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/generated/include> $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The layers' own dependencies, linked privately (for a static library they travel as link-only)
target_link_libraries(ocio_tonemap PUBLIC OpenColorIO::OpenColorIO
  PRIVATE $<BUILD_INTERFACE:otm_ocio> Imath::Imath OpenImageIO::OpenImageIO_Util Threads::Threads)
set_target_properties(ocio_tonemap PROPERTIES VERSION ${PROJECT_VERSION}
  SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR} POSITION_INDEPENDENT_CODE ON
  EXPORT_NAME ocio_tonemap)
if(BUILD_SHARED_LIBS)
  # The static layers' symbols stay inside the shared library
  target_link_options(ocio_tonemap PRIVATE "LINKER:--exclude-libs,ALL")
endif()
