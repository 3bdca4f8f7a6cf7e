find_package(GTest REQUIRED)
include(GoogleTest)

function(otm_test name label)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE otm_image otm_ocio otm_scenes GTest::gtest GTest::gtest_main ${ARGN})
  target_compile_definitions(${name} PRIVATE
    OTM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" OTM_BINARY_DIR="${PROJECT_BINARY_DIR}"
    OTM_CLI="$<TARGET_FILE:ocio-tonemap>")
  add_dependencies(${name} ocio-tonemap)
  gtest_discover_tests(${name} PROPERTIES LABELS "${label}" DISCOVERY_TIMEOUT 60)
endfunction()

otm_test(test_core core)
otm_test(test_io core)
otm_test(test_cli core)
otm_test(test_config config)

# The config in OCIO 2.6 (PyPI wheel in build/venv, made by scripts/setup.sh --venv)
add_test(NAME config.ocio26_parity
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/py/ocio26_parity.py ${PROJECT_BINARY_DIR}/venv
          ${PROJECT_SOURCE_DIR}/ocio/config.ocio $<TARGET_FILE:test_config> ${PROJECT_BINARY_DIR}/test-tmp/ocio26)
set_tests_properties(config.ocio26_parity PROPERTIES LABELS config SKIP_RETURN_CODE 77)
otm_test(test_plugin plugin)
otm_test(test_bloom bloom)
otm_test(test_extremes extremes)
otm_test(test_badinput badinput)
otm_test(test_pipeline pipeline)
otm_test(test_local local)

# libFuzzer target (configure with CXX=clang++ -DOCIO_TONEMAP_FUZZ=ON; see scripts/fuzz.sh)
if(OCIO_TONEMAP_FUZZ)
  add_executable(fuzz_read_tonemap fuzz/fuzz_read_tonemap.cpp)
  target_compile_options(fuzz_read_tonemap PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_read_tonemap PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_read_tonemap PRIVATE otm_image otm_ocio)
endif()
otm_test(test_adaptive adaptive)
# GPU harness (OSMesa, Mesa's off-screen OpenGL; libosmesa6-dev): tests only
find_library(OSMESA_LIBRARY OSMesa)
find_path(OSMESA_INCLUDE GL/osmesa.h)
if(OSMESA_LIBRARY AND OSMESA_INCLUDE)
  add_library(otm_gpu_harness STATIC gpu/gpu.cpp)
  target_include_directories(otm_gpu_harness PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${OSMESA_INCLUDE})
  target_link_libraries(otm_gpu_harness PUBLIC otm_ocio ${OSMESA_LIBRARY})
  otm_test(test_gpu gpu otm_gpu_harness)
else()
  message(STATUS "OSMesa not found: the GPU harness and the gpu tests are not built")
endif()
