# Layers, bottom to top; nothing depends on a target above it (docs/architecture.md).
#   otm_ops     operator maths: colour, statistics, the operators, the engine, local adaptation.
#               No I/O, no OCIO
#               (OIIO's thread pool only, from OpenImageIO_Util).
#   otm_ocio    the OCIO adapter (plugin/CMakeLists.txt): config generation, look recognition,
#               dynamic properties. OCIO only.
#   otm_image   images (plugin/CMakeLists.txt): file I/O, bloom, night blur, auto, the pipeline.
#   tools       the CLI, the benchmarks (their own program), the procedural scenes.
add_library(otm_ops STATIC
  core/color.cpp core/encoding.cpp core/image.cpp core/stats.cpp core/stats_json.cpp util/format.cpp
  io/output_file.cpp operators/registry.cpp operators/gamma/gamma.cpp operators/normalize/normalize.cpp
  operators/ward94/ward94.cpp operators/reinhard/reinhard.cpp operators/night/night.cpp
  engine/calibration.cpp engine/tonemap.cpp ${PROJECT_SOURCE_DIR}/plugin/src/temporal.cpp
  ${PROJECT_SOURCE_DIR}/plugin/src/local.cpp)
# Public headers: plugin/include/ocio_tonemap/ only (they include nothing else of ours); src/
# holds the internal headers, for this tree's targets only
target_include_directories(otm_ops PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/plugin/include>
                                          $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
                                          $<INSTALL_INTERFACE:include>)
target_link_libraries(otm_ops PUBLIC Imath::Imath OpenImageIO::OpenImageIO_Util nlohmann_json::nlohmann_json
                                     Threads::Threads)
set_target_properties(otm_ops PROPERTIES POSITION_INDEPENDENT_CODE ON)
# pocketfft (BSD-3, header-only, vendored) for local adaptation's DCT: a system include, so that
# its code is not held to our warnings
target_include_directories(otm_ops SYSTEM PRIVATE ${PROJECT_SOURCE_DIR}/third_party/pocketfft)
# The statistics' and the engine's block loops vectorise only when FP compares may not trap
# (nothing here reads the FP environment); results are the same either way
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(core/stats.cpp engine/tonemap.cpp operators/registry.cpp
    operators/reinhard/reinhard.cpp operators/night/night.cpp PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
endif()

# The procedural scenes (demo, tests, benchmarks)
add_library(otm_scenes STATIC scenes/scenes.cpp)
target_link_libraries(otm_scenes PUBLIC otm_ops)

add_executable(ocio-tonemap cli/main.cpp cli/args.cpp cli/progress.cpp)
target_link_libraries(ocio-tonemap PRIVATE otm_image otm_ocio otm_scenes)
target_compile_definitions(ocio-tonemap PRIVATE OTM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The benchmarks: not part of the shipped CLI
add_executable(ocio-tonemap-bench bench/main.cpp bench/bench.cpp bench/bench_engines.cpp bench/bench_local.cpp cli/args.cpp)
target_link_libraries(ocio-tonemap-bench PRIVATE otm_image otm_ocio otm_scenes)
target_compile_definitions(ocio-tonemap-bench PRIVATE OTM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Installation: cmake/install.cmake
