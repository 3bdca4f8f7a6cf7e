add_executable(ocio-tonemap main.cpp progress.cpp)
target_link_libraries(ocio-tonemap PRIVATE otm_io otm_ocio otm_scenes otm_options)
target_compile_definitions(ocio-tonemap PRIVATE OTM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
