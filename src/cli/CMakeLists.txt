# ocio-tonemap: one file per command (cmd_*.cpp), what they share, the usage texts
add_executable(ocio-tonemap main.cpp usage.cpp common.cpp config.cpp shot.cpp cmd_analyze.cpp cmd_apply.cpp
  cmd_apply_shot.cpp cmd_bloom.cpp cmd_demo.cpp cmd_make_config.cpp cmd_plan.cpp cmd_scenes.cpp cmd_score.cpp progress.cpp)
target_link_libraries(ocio-tonemap PRIVATE otm_io otm_ocio otm_scenes otm_options)
target_compile_definitions(ocio-tonemap PRIVATE OTM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
