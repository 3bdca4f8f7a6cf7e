# otm_ocio: the OCIO adapter (the plugin): config generation from the operator registry, look
# recognition from the config's tags, measuring for a look, dynamic properties. OCIO only.
add_library(otm_ocio STATIC src/plugin.cpp ../src/config/naming.cpp ../src/config/config_builder.cpp)
add_library(ocio_tonemap::ocio ALIAS otm_ocio)
target_include_directories(otm_ocio PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(otm_ocio PUBLIC otm_ops OpenColorIO::OpenColorIO)
target_compile_definitions(otm_ocio PRIVATE OTM_PROJECT_VERSION="${PROJECT_VERSION}"
                                            OTM_OCIO_PROFILE="${OCIO_TONEMAP_OCIO_PROFILE}")
set_target_properties(otm_ocio PROPERTIES POSITION_INDEPENDENT_CODE ON)

# otm_image: image files, the spatial steps (bloom, night blur), the auto policy, the pipeline.
add_library(otm_image STATIC src/bloom.cpp src/bloom_pocketfft.cpp src/night.cpp src/local.cpp src/auto.cpp
  ../src/io/image_io.cpp ../src/pipeline/pipeline.cpp)
add_library(ocio_tonemap::image ALIAS otm_image)
target_include_directories(otm_image PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(otm_image PUBLIC otm_ops OpenImageIO::OpenImageIO OpenEXR::OpenEXR)
# pocketfft (BSD-3, header-only, vendored): a system include, so that its code is not held to our warnings
target_include_directories(otm_image SYSTEM PRIVATE ${PROJECT_SOURCE_DIR}/third_party/pocketfft)
set_target_properties(otm_image PROPERTIES POSITION_INDEPENDENT_CODE ON)
install(TARGETS otm_ocio otm_image ARCHIVE DESTINATION lib)
install(DIRECTORY include/ DESTINATION include)
