add_library(otm_core STATIC
  core/color.cpp core/image.cpp core/stats.cpp util/format.cpp
  operators/registry.cpp operators/gamma/gamma.cpp operators/normalize/normalize.cpp
  operators/ward94/ward94.cpp operators/reinhard/reinhard.cpp operators/night/night.cpp
  engine/calibration.cpp engine/tonemap.cpp
  scenes/scenes.cpp
  config/naming.cpp config/config_builder.cpp)
target_include_directories(otm_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                           $<INSTALL_INTERFACE:include/ocio_tonemap_core>)
target_compile_definitions(otm_core PRIVATE OTM_PROJECT_VERSION="${PROJECT_VERSION}"
                                             OTM_OCIO_PROFILE="${OCIO_TONEMAP_OCIO_PROFILE}")
target_link_libraries(otm_core PUBLIC OpenColorIO::OpenColorIO OpenImageIO::OpenImageIO
                                      OpenEXR::OpenEXR Imath::Imath Threads::Threads)
set_target_properties(otm_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The statistics' and the engine's block loops vectorise only when FP compares may not trap
# (nothing here reads the FP environment); results are the same either way
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(core/stats.cpp engine/tonemap.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
endif()

add_executable(ocio-tonemap cli/main.cpp cli/args.cpp cli/bench.cpp cli/bench_engines.cpp)
target_link_libraries(ocio-tonemap PRIVATE otm_core ocio_tonemap_plugin)
target_compile_definitions(ocio-tonemap PRIVATE OTM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

install(TARGETS otm_core ARCHIVE DESTINATION lib)
install(TARGETS ocio-tonemap RUNTIME DESTINATION bin)
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/ DESTINATION include/ocio_tonemap_core FILES_MATCHING PATTERN "*.h")
install(DIRECTORY ${PROJECT_SOURCE_DIR}/ocio/ DESTINATION share/ocio-tonemap/ocio)
