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
set(OTM_FFT_SOURCES src/bloom_fft_sse2_f64.cpp src/bloom_fft_avx2_f64.cpp src/bloom_fft_avx512_f64.cpp
  src/bloom_fft_sse2_f32.cpp src/bloom_fft_avx2_f32.cpp src/bloom_fft_avx512_f32.cpp)
add_library(otm_image STATIC src/bloom.cpp ${OTM_FFT_SOURCES} src/night.cpp src/auto.cpp
  ../src/io/image_io.cpp ../src/pipeline/pipeline.cpp)
add_library(ocio_tonemap::image ALIAS otm_image)
target_include_directories(otm_image PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(otm_image PUBLIC otm_ops OpenImageIO::OpenImageIO OpenEXR::OpenEXR)
set_target_properties(otm_image PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The fft method's lanes: no contraction into FMA, which only some instruction sets have, so that
# every set rounds the same and gives the same bits (bloom_fft_impl.h)
set_source_files_properties(${OTM_FFT_SOURCES} PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
install(TARGETS otm_ocio otm_image ARCHIVE DESTINATION lib)
install(DIRECTORY include/ DESTINATION include)
