find_package(GTest REQUIRED)
include(GoogleTest)

function(otm_test name label)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE otm_io otm_ocio otm_scenes otm_options GTest::gtest GTest::gtest_main ${ARGN})
  target_compile_definitions(${name} PRIVATE
    OTM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" OTM_BINARY_DIR="${PROJECT_BINARY_DIR}"
    OTM_CLI="$<TARGET_FILE:ocio-tonemap>")
  add_dependencies(${name} ocio-tonemap)
  gtest_discover_tests(${name} PROPERTIES LABELS "${label}" DISCOVERY_TIMEOUT 60)
endfunction()

otm_test(test_core core)
otm_test(test_io core)
otm_test(test_plate io)
otm_test(test_cli core)
otm_test(test_temporal core)
otm_test(test_shots io)
otm_test(test_config config)
otm_test(test_hosts config)
otm_test(test_merge config)
otm_test(test_curve_look config)

# The config in OCIO 2.6 (PyPI wheel in build/venv, made by scripts/setup.sh --venv)
add_test(NAME config.ocio26_parity
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/py/ocio26_parity.py ${PROJECT_BINARY_DIR}/venv
          ${PROJECT_SOURCE_DIR}/ocio/config.ocio $<TARGET_FILE:test_config> ${PROJECT_BINARY_DIR}/test-tmp/ocio26)
set_tests_properties(config.ocio26_parity PROPERTIES LABELS config SKIP_RETURN_CODE 77)
# scripts/release.sh: dist/ names, SHA256SUMS, each .ocioz against its folder in OCIO 2.6
add_test(NAME config.release_dist
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/py/release_dist.py ${PROJECT_BINARY_DIR}/venv ${PROJECT_SOURCE_DIR}
          ${PROJECT_BINARY_DIR} ${PROJECT_BINARY_DIR}/test-tmp/release ${PROJECT_VERSION} ${OCIO_TONEMAP_OCIO_PROFILE})
set_tests_properties(config.release_dist PROPERTIES LABELS config SKIP_RETURN_CODE 77 TIMEOUT 300)
# scripts/ociom.sh: ociomergeconfigs (OCIO 2.6) with our .ociom into the newest ACES configs
add_test(NAME config.ociom_merge
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/py/ociom_merge.py ${PROJECT_BINARY_DIR}/venv ${PROJECT_SOURCE_DIR}
          ${PROJECT_BINARY_DIR} $<TARGET_FILE:ocio-tonemap> ${PROJECT_BINARY_DIR}/test-tmp/ociom)
set_tests_properties(config.ociom_merge PROPERTIES LABELS config SKIP_RETURN_CODE 77 TIMEOUT 300)
# Every command of README.md, as a user types it (placeholders made real, [options] both ways)
add_test(NAME readme.commands
  COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/py/readme_commands.py ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
          ${PROJECT_BINARY_DIR}/test-tmp/readme)
set_tests_properties(readme.commands PROPERTIES LABELS readme TIMEOUT 900 SKIP_RETURN_CODE 77)
# Histogram adjustment against its authors' code, Radiance's pcond (not in Debian: set
# OTM_PCOND_DIR to a folder with pcond and pfilt, e.g. built by scripts/build_pcond.sh; skipped without)
set(OTM_PCOND_DIR "$ENV{OTM_PCOND_DIR}" CACHE PATH "folder with Radiance's pcond and pfilt (parity.pcond)")
add_test(NAME parity.pcond
  COMMAND python3 ${PROJECT_SOURCE_DIR}/scripts/pcond_parity.py $<TARGET_FILE:ocio-tonemap>
          "${OTM_PCOND_DIR}" ${PROJECT_BINARY_DIR}/test-tmp/pcond --shared ${PROJECT_SOURCE_DIR}/../shared/hdr/openexr-images
          --check)
set_tests_properties(parity.pcond PROPERTIES LABELS operators TIMEOUT 300 SKIP_RETURN_CODE 77)
otm_test(test_plugin plugin)
# The host API as a host links it: the ocio_tonemap library alone (static, or shared with only
# OTM_API exported)
add_executable(test_host test_host.cpp)
target_link_libraries(test_host PRIVATE ocio_tonemap::ocio_tonemap Imath::Imath OpenImageIO::OpenImageIO GTest::gtest
  GTest::gtest_main)
target_compile_definitions(test_host PRIVATE OTM_SOURCE_DIR="${PROJECT_SOURCE_DIR}" OTM_BINARY_DIR="${PROJECT_BINARY_DIR}"
  OTM_CLI="$<TARGET_FILE:ocio-tonemap>")
add_dependencies(test_host ocio-tonemap)
gtest_discover_tests(test_host PROPERTIES LABELS plugin DISCOVERY_TIMEOUT 60)
add_executable(test_host_temporal test_host_temporal.cpp)
target_link_libraries(test_host_temporal PRIVATE ocio_tonemap::ocio_tonemap GTest::gtest GTest::gtest_main)
gtest_discover_tests(test_host_temporal PROPERTIES LABELS plugin DISCOVERY_TIMEOUT 60)
otm_test(test_bloom bloom)
otm_test(test_extremes extremes)
otm_test(test_badinput badinput)
otm_test(test_pipeline pipeline)
otm_test(test_local local)
otm_test(test_drago operators)
otm_test(test_ward97 operators)
otm_test(test_fattal operators)
otm_test(test_tmqi metrics)

# libFuzzer target (configure with CXX=clang++ -DOCIO_TONEMAP_FUZZ=ON; see scripts/fuzz.sh)
if(OCIO_TONEMAP_FUZZ)
  add_executable(fuzz_read_tonemap fuzz/fuzz_read_tonemap.cpp)
  target_compile_options(fuzz_read_tonemap PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_read_tonemap PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_read_tonemap PRIVATE otm_io otm_ocio)
  # The option parser and the option values' parsers
  add_executable(fuzz_args fuzz/fuzz_args.cpp)
  target_compile_options(fuzz_args PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_args PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(fuzz_args PRIVATE otm_io otm_ocio otm_options)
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

# Packaging tests: not in the sanitizer and fuzzing builds (an instrumented static library
# needs the sanitizer runtime in every consumer; those builds test memory, not packaging)
if(NOT OCIO_TONEMAP_SANITIZE AND NOT OCIO_TONEMAP_FUZZ)
  # The installed package: cmake --install into a temporary prefix, moved; a consumer project
  # (tests/consumer) built against it with find_package and with pkg-config; its pixels against
  # the installed CLI's
  add_test(NAME install.consumer
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
            ${PROJECT_BINARY_DIR}/test-tmp/consumer)
  set_tests_properties(install.consumer PROPERTIES LABELS install TIMEOUT 600)

  # The Python module: pip install . into build/venv (scripts/setup.sh --venv), then measure /
  # set_exposure against the CLI and PyOpenColorIO 2.6 (tests/py/test_python_module.py)
  add_test(NAME python.module
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/py/python_module.sh ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
            $<TARGET_FILE:ocio-tonemap> ${PROJECT_BINARY_DIR}/test-tmp/python)
  set_tests_properties(python.module PROPERTIES LABELS python SKIP_RETURN_CODE 77 TIMEOUT 900
                       RESOURCE_LOCK python_venv)

  # A shot on a real OpenCue farm: Cuebot built from ../shared/opencue, PostgreSQL, RQD;
  # python -m ocio_tonemap.farm opencue from pip install '.[opencue]' (tests/py/farm_opencue.py).
  # It shares build/venv and its Python build folder with python.module, so never beside it.
  add_test(NAME farm.opencue
    COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/py/farm_opencue.py ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR}
            $<TARGET_FILE:ocio-tonemap> ${PROJECT_BINARY_DIR}/test-tmp/farm)
  set_tests_properties(farm.opencue PROPERTIES LABELS farm SKIP_RETURN_CODE 77 TIMEOUT 1500
                       RESOURCE_LOCK python_venv)
endif()
