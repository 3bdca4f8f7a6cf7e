# ocio-tonemap plugin: measures images and drives the config's dynamic properties.
add_library(ocio_tonemap_plugin STATIC src/plugin.cpp src/bloom.cpp src/bloom_pocketfft.cpp src/night.cpp
  src/auto.cpp)
add_library(ocio_tonemap::plugin ALIAS ocio_tonemap_plugin)
target_include_directories(ocio_tonemap_plugin PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(ocio_tonemap_plugin PUBLIC otm_core)
# pocketfft (BSD-3, header-only, vendored): a system include, so that its code is not held to our warnings
target_include_directories(ocio_tonemap_plugin SYSTEM PRIVATE ${PROJECT_SOURCE_DIR}/third_party/pocketfft)
set_target_properties(ocio_tonemap_plugin PROPERTIES POSITION_INDEPENDENT_CODE ON)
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
