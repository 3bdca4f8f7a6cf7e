# ocio-tonemap plugin: measures images and drives the config's dynamic properties.
set(OTM_FFT_SOURCES src/bloom_fft_sse2_f64.cpp src/bloom_fft_avx2_f64.cpp src/bloom_fft_avx512_f64.cpp
  src/bloom_fft_sse2_f32.cpp src/bloom_fft_avx2_f32.cpp src/bloom_fft_avx512_f32.cpp)
add_library(ocio_tonemap_plugin STATIC src/plugin.cpp src/bloom.cpp ${OTM_FFT_SOURCES}
  src/bloom_pocketfft.cpp src/night.cpp src/auto.cpp)
add_library(ocio_tonemap::plugin ALIAS ocio_tonemap_plugin)
target_include_directories(ocio_tonemap_plugin PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(ocio_tonemap_plugin PUBLIC otm_core)
# pocketfft (BSD-3, header-only, vendored): a system include, so that its code is not held to our warnings
target_include_directories(ocio_tonemap_plugin SYSTEM PRIVATE ${PROJECT_SOURCE_DIR}/third_party/pocketfft)
set_target_properties(ocio_tonemap_plugin PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The fft method's lanes: no contraction into FMA, which only some instruction sets have, so that
# every set rounds the same and gives the same bits (bloom_fft_impl.h)
set_source_files_properties(${OTM_FFT_SOURCES} PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")
install(TARGETS ocio_tonemap_plugin ARCHIVE DESTINATION lib)
install(DIRECTORY include/ DESTINATION include)

# GPU harness (OSMesa, Mesa's off-screen OpenGL): libosmesa6-dev
find_library(OSMESA_LIBRARY OSMesa)
find_path(OSMESA_INCLUDE GL/osmesa.h)
if(OSMESA_LIBRARY AND OSMESA_INCLUDE)
  add_library(ocio_tonemap_gpu STATIC src/gpu.cpp)
  target_include_directories(ocio_tonemap_gpu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include ${OSMESA_INCLUDE})
  target_link_libraries(ocio_tonemap_gpu PUBLIC ocio_tonemap_plugin ${OSMESA_LIBRARY})
  set(OTM_HAVE_OSMESA ON PARENT_SCOPE)
else()
  message(STATUS "OSMesa not found: the GPU harness and the gpu tests are not built")
endif()
