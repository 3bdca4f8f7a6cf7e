# The benchmarks: their own program, not part of the shipped CLI
add_executable(ocio-tonemap-bench main.cpp bench.cpp bench_engines.cpp bench_local.cpp bench_curves.cpp bench_curve_grades.cpp)
target_link_libraries(ocio-tonemap-bench PRIVATE otm_io otm_ocio otm_scenes otm_options)
target_compile_definitions(ocio-tonemap-bench PRIVATE OTM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
